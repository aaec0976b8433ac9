// SPDX-License-Identifier: GPL-3.0-or-later
// The kernels' ParallelFor on vtkSMPTools (its thread count: --threads),
// written once for every filter.
#pragma once

#include "MeshMarkIOModule.h"
#include "mesh/parallel_for.h"

namespace meshmark
{
/// A ParallelFor that splits [begin, end) into chunks of `grain` items
/// run by vtkSMPTools.
MESHMARKIO_EXPORT ParallelFor SMPParallelFor(std::size_t grain);

/// SMPParallelFor(1) when vtkSMPTools has two threads or more, else empty:
/// for kernels that start work ahead only when it can run beside.
MESHMARKIO_EXPORT ParallelFor SMPConcurrent();
} // namespace meshmark
