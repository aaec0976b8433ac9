// SPDX-License-Identifier: GPL-3.0-or-later
// The batch's ranks over Open MPI (when built with it: MESHMARK_WITH_MPI).
#pragma once

#include "cluster.h"

#include <memory>

namespace meshmark
{
/// Under mpirun: MPI initialised, the world's ranks (finalised when the
/// object goes). Not under mpirun: nullptr. Throws std::runtime_error
/// when run under mpirun by a meshmark built without MPI (every rank
/// would do the whole job).
std::unique_ptr<Cluster> StartCluster();
} // namespace meshmark
