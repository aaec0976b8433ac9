// SPDX-License-Identifier: GPL-3.0-or-later
// Closest points on a triangle mesh's surface for many query points at once,
// in parallel (vtkSMPTools). The hierarchy is the kernels' TriangleBvh: built
// on one thread, exact point-triangle distances, ties to the lowest face
// index, so the results are the same bits whatever the thread count or run.
// Private to the module.
#pragma once

#include "geometry/triangle_bvh.h"
#include "mesh/mesh_types.h"

#include <vector>

namespace meshmark
{
class ClosestPoints
{
public:
  /// Builds the hierarchy over `target` once; target must outlive this.
  explicit ClosestPoints(const TriMesh& target);

  /// One hit per query point (xyz interleaved).
  std::vector<ClosestHit> Query(const std::vector<double>& points) const;
  /// Distances only.
  std::vector<double> Distances(const std::vector<double>& points) const;

private:
  TriangleBvh Bvh;
};
} // namespace meshmark
