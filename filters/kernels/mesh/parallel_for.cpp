// SPDX-License-Identifier: GPL-3.0-or-later
#include "parallel_for.h"

namespace meshmark
{
void SequentialFor(std::size_t begin,
  std::size_t end,
  const std::function<void(std::size_t, std::size_t)>& body)
{
  body(begin, end);
}
} // namespace meshmark
