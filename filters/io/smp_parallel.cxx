// SPDX-License-Identifier: GPL-3.0-or-later
#include "smp_parallel.h"

#include "vtkSMPTools.h"

namespace meshmark
{
ParallelFor SMPParallelFor(std::size_t grain)
{
  return
    [grain](std::size_t b, std::size_t e, const std::function<void(std::size_t, std::size_t)>& body)
  {
    vtkSMPTools::For(static_cast<vtkIdType>(b),
      static_cast<vtkIdType>(e),
      static_cast<vtkIdType>(grain),
      [&](vtkIdType s, vtkIdType t)
      { body(static_cast<std::size_t>(s), static_cast<std::size_t>(t)); });
  };
}

ParallelFor SMPConcurrent()
{
  if (vtkSMPTools::GetEstimatedNumberOfThreads() > 1)
    return SMPParallelFor(1);
  return {};
}
} // namespace meshmark
