// SPDX-License-Identifier: GPL-3.0-or-later
// Area-uniform random points on a triangle mesh (the sampling of the Metro
// tool's surface-to-surface distances), deterministic for a seed.
#pragma once

#include "mesh/mesh_types.h"

#include <cstdint>

namespace meshmark
{
/// `count` points, xyz interleaved: a triangle is picked with probability
/// proportional to its area, then a uniform point inside it.
std::vector<double> SampleSurface(const TriMeshView& mesh, std::size_t count, std::uint64_t seed);

/// Total surface area.
double SurfaceArea(const TriMeshView& mesh);
} // namespace meshmark
