// SPDX-License-Identifier: GPL-3.0-or-later
// Reference geodesic distances from CGAL, to measure our fast marching
// against (tests and benchmarks only; not linked into the tool):
// exact polyhedral geodesics (Surface_mesh_shortest_path, Xin-Wang) and the
// heat method (Heat_method_3, Crane et al.).
#pragma once

#include "geometry/fast_marching.h"
#include "mesh/mesh_types.h"

#include <vector>

namespace meshmark
{
/// Exact geodesic distance of every vertex from a point inside a face.
/// The mesh must be a manifold triangle mesh (vertex order is kept).
std::vector<double> CgalExactGeodesicDistances(const TriMeshView& mesh, const SurfacePoint& source);

/// Heat-method distances from one vertex, precomputation included.
/// intrinsic_delaunay: CGAL's Intrinsic_Delaunay mode (else Direct).
std::vector<double> CgalHeatGeodesicDistances(const TriMeshView& mesh,
  Index source_vertex,
  bool intrinsic_delaunay = false);
} // namespace meshmark
