// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh operations taken from CGAL 5.5 (Polygon_mesh_processing,
// Surface_mesh_simplification, Subdivision_method_3). CGAL is a heavy
// header library: it is included in cgal_mesh_ops.cpp only.
#pragma once

#include "mesh/mesh_types.h"

namespace meshmark
{
/// Edge-collapse simplification with Lindstrom-Turk cost and placement,
/// removing `percent_faces_removed` % of the faces.
TriMesh LindstromTurkSimplify(const TriMeshView& mesh, double percent_faces_removed);

/// One iteration of sqrt(3) subdivision (Kobbelt).
TriMesh Sqrt3Subdivide(const TriMeshView& mesh);

/// Isotropic remeshing to a target edge length of `factor` times the mean
/// edge length of the input (3 iterations, borders kept).
/// Runs in a child process: CGAL 5.5 crashes on some meshes, which then
/// gives std::runtime_error instead.
TriMesh IsotropicRemesh(const TriMeshView& mesh, double factor);

/// CGAL's approximate Hausdorff distance from a to b (one-sided), with
/// `points_per_area_unit` samples: an independent check of our metrics.
double CgalApproximateHausdorff(const TriMeshView& a,
  const TriMeshView& b,
  double points_per_area_unit);
} // namespace meshmark
