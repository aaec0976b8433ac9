// SPDX-License-Identifier: GPL-3.0-or-later
// Basic geometric quantities of triangle meshes.
#pragma once

#include "mesh/mesh_types.h"
#include "mesh/vec3.h"

#include <array>

namespace meshmark
{
/// Mean of the vertex positions.
Vec3 VertexCentroid(const double* xyz, std::size_t n);
/// Centre of mass of the surface (triangle centroids weighted by area).
/// Falls back to the vertex centroid when the total area is zero.
Vec3 SurfaceCentroid(const TriMeshView& mesh);
/// Cross product (b - a) x (c - a): the triangle's normal, its length
/// twice the area. Inline: the normal-bin search calls it per cost
/// evaluation.
inline Vec3 TriangleNormal(const double* a, const double* b, const double* c)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  return { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0] };
}
/// Unit normal of every face (zero for a degenerate face), xyz interleaved;
/// areas (optional) receives each face's area.
std::vector<double> UnitFaceNormals(const TriMeshView& mesh, std::vector<double>* areas = nullptr);
/// One third of the area of every triangle incident to each vertex.
std::vector<double> VertexAreas(const TriMeshView& mesh);
/// y = A x + t for every point of xyz (interleaved), in place; m is a
/// row-major 4x4 affine matrix (its last row is ignored).
void ApplyAffine(const std::array<double, 16>& m, std::vector<double>& xyz);
/// Length of the diagonal of the axis-aligned bounding box.
double BoundingBoxDiagonal(const double* xyz, std::size_t n);
/// Mean distance from the vertices to their centroid (the benchmark's d-bar).
double MeanDistanceToCentroid(const double* xyz, std::size_t n);
} // namespace meshmark
