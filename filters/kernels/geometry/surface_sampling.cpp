// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/surface_sampling.h"

#include "crypto/keyed_prf.h"

#include <algorithm>
#include <cmath>

namespace meshmark
{
namespace
{
double Area(const TriMeshView& m, std::size_t f)
{
  const double* a = m.xyz + 3 * m.tri[3 * f];
  const double* b = m.xyz + 3 * m.tri[3 * f + 1];
  const double* c = m.xyz + 3 * m.tri[3 * f + 2];
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double x = u[1] * v[2] - u[2] * v[1], y = u[2] * v[0] - u[0] * v[2],
               z = u[0] * v[1] - u[1] * v[0];
  return 0.5 * std::sqrt(x * x + y * y + z * z);
}
} // namespace

double SurfaceArea(const TriMeshView& m)
{
  double s = 0;
  for (std::size_t f = 0; f < m.num_faces; ++f)
    s += Area(m, f);
  return s;
}

std::vector<double> SampleSurface(const TriMeshView& m, std::size_t count, std::uint64_t seed)
{
  std::vector<double> cumulative(m.num_faces);
  double total = 0;
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    total += Area(m, f);
    cumulative[f] = total;
  }
  std::vector<double> out;
  if (!(total > 0))
    return out;
  out.reserve(3 * count);
  KeyedStream rng(SeedKey(seed), "surface-sampling");
  for (std::size_t i = 0; i < count; ++i)
  {
    const double pick = rng.NextDouble() * total;
    std::size_t f = static_cast<std::size_t>(
      std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    f = std::min(f, m.num_faces - 1);
    // Uniform barycentric coordinates: sqrt trick.
    const double r1 = std::sqrt(rng.NextDouble()), r2 = rng.NextDouble();
    const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
    const double* a = m.xyz + 3 * m.tri[3 * f];
    const double* b = m.xyz + 3 * m.tri[3 * f + 1];
    const double* c = m.xyz + 3 * m.tri[3 * f + 2];
    for (int k = 0; k < 3; ++k)
      out.push_back(wa * a[k] + wb * b[k] + wc * c[k]);
  }
  return out;
}
} // namespace meshmark
