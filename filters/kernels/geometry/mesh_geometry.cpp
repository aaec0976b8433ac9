// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/mesh_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meshmark
{
namespace
{
double TriangleArea(const double* a, const double* b, const double* c)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double x = u[1] * v[2] - u[2] * v[1];
  const double y = u[2] * v[0] - u[0] * v[2];
  const double z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}
} // namespace

Vec3 VertexCentroid(const double* xyz, std::size_t n)
{
  Vec3 c{ 0, 0, 0 };
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      c[k] += xyz[3 * i + k];
  if (n > 0)
    for (double& v : c)
      v /= static_cast<double>(n);
  return c;
}

Vec3 SurfaceCentroid(const TriMeshView& m)
{
  Vec3 c{ 0, 0, 0 };
  double total = 0;
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const double* a = m.xyz + 3 * m.tri[3 * f];
    const double* b = m.xyz + 3 * m.tri[3 * f + 1];
    const double* d = m.xyz + 3 * m.tri[3 * f + 2];
    const double area = TriangleArea(a, b, d);
    for (int k = 0; k < 3; ++k)
      c[k] += area * (a[k] + b[k] + d[k]) / 3.0;
    total += area;
  }
  if (!(total > 0))
    return VertexCentroid(m.xyz, m.num_vertices);
  for (double& v : c)
    v /= total;
  return c;
}

std::vector<double> VertexAreas(const TriMeshView& m)
{
  std::vector<double> area(m.num_vertices, 0.0);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const Index* t = m.tri + 3 * f;
    const double a = TriangleArea(m.xyz + 3 * t[0], m.xyz + 3 * t[1], m.xyz + 3 * t[2]) / 3.0;
    for (int k = 0; k < 3; ++k)
      area[t[k]] += a;
  }
  return area;
}

void ApplyAffine(const std::array<double, 16>& M, std::vector<double>& xyz)
{
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
  {
    const double x = xyz[i], y = xyz[i + 1], z = xyz[i + 2];
    for (std::size_t r = 0; r < 3; ++r)
      xyz[i + r] = M[4 * r] * x + M[4 * r + 1] * y + M[4 * r + 2] * z + M[4 * r + 3];
  }
}

double BoundingBoxDiagonal(const double* xyz, std::size_t n)
{
  if (n == 0)
    return 0;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k)
    lo[k] = hi[k] = xyz[k];
  for (std::size_t i = 1; i < n; ++i)
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], xyz[3 * i + k]);
      hi[k] = std::max(hi[k], xyz[3 * i + k]);
    }
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

double MeanDistanceToCentroid(const double* xyz, std::size_t n)
{
  const Vec3 c = VertexCentroid(xyz, n);
  double s = 0;
  for (std::size_t i = 0; i < n; ++i)
    s += std::sqrt((xyz[3 * i] - c[0]) * (xyz[3 * i] - c[0]) +
                   (xyz[3 * i + 1] - c[1]) * (xyz[3 * i + 1] - c[1]) +
                   (xyz[3 * i + 2] - c[2]) * (xyz[3 * i + 2] - c[2]));
  return n ? s / static_cast<double>(n) : 0;
}
std::vector<double> UnitFaceNormals(const TriMeshView& m, std::vector<double>* areas)
{
  std::vector<double> n(3 * m.num_faces);
  if (areas)
    areas->resize(m.num_faces);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const Index* t = m.tri + 3 * f;
    const Vec3 v = TriangleNormal(m.xyz + 3 * t[0], m.xyz + 3 * t[1], m.xyz + 3 * t[2]);
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k)
      n[3 * f + static_cast<std::size_t>(k)] = l > 0 ? v[static_cast<std::size_t>(k)] / l : 0.0;
    if (areas)
      (*areas)[f] = 0.5 * l;
  }
  return n;
}
} // namespace meshmark
