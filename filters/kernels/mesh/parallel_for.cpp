// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/parallel_for.h"

#include <exception>

namespace meshmark
{
void SequentialFor(std::size_t begin,
  std::size_t end,
  const std::function<void(std::size_t, std::size_t)>& body)
{
  body(begin, end);
}

void RunBoth(const ParallelFor& parallel,
  const std::function<void()>& a,
  const std::function<void()>& b)
{
  if (!parallel)
  {
    a();
    b();
    return;
  }
  std::exception_ptr error[2];
  parallel(0,
    2,
    [&](std::size_t begin, std::size_t end)
    {
      for (std::size_t i = begin; i < end; ++i)
        try
        {
          (i == 0 ? a : b)();
        }
        catch (...)
        {
          error[i] = std::current_exception();
        }
    });
  for (const auto& e : error)
    if (e)
      std::rethrow_exception(e);
}
} // namespace meshmark
