// SPDX-License-Identifier: GPL-3.0-or-later
// Basic geometric quantities of triangle meshes.
#pragma once

#include "mesh_types.h"

#include <array>

namespace meshmark
{
using Vec3 = std::array<double, 3>;

/// Mean of the vertex positions.
Vec3 VertexCentroid(const double* xyz, std::size_t n);
/// Centre of mass of the surface (triangle centroids weighted by area).
/// Falls back to the vertex centroid when the total area is zero.
Vec3 SurfaceCentroid(const TriMeshView& mesh);
/// One third of the area of every triangle incident to each vertex.
std::vector<double> VertexAreas(const TriMeshView& mesh);
/// Length of the diagonal of the axis-aligned bounding box.
double BoundingBoxDiagonal(const double* xyz, std::size_t n);
/// Mean distance from the vertices to their centroid (the benchmark's d-bar).
double MeanDistanceToCentroid(const double* xyz, std::size_t n);
} // namespace meshmark
