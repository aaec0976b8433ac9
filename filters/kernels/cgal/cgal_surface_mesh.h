// SPDX-License-Identifier: GPL-3.0-or-later
// Inside the CGAL wrappers only (not installed): the surface mesh type they
// share and the conversions to and from the kernels' triangle meshes. Each
// wrapper is a translation unit of its own, so that no one compiles every
// CGAL package (the build's slowest units).
#pragma once

#include "mesh/mesh_types.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

namespace meshmark::cgal
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

/// A CGAL surface mesh of m's triangles; the soup is repaired and oriented
/// first, so that meshes with non-manifold spots still convert (CGAL
/// duplicates such vertices). Throws InputError when no face is left.
Mesh ToCgal(const TriMeshView& m);
/// The triangles of m (polygons fanned), its live vertices renumbered.
TriMesh FromCgal(const Mesh& m);
} // namespace meshmark::cgal
