// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

#include "normal_bins.h"

#include <cmath>
#include <random>

namespace meshmark_test
{
meshmark::TriMesh SplitAtSeam(const meshmark::TriMesh& m, std::vector<meshmark::Index>* copies)
{
  const std::size_t nf = m.num_faces(), nv = m.num_vertices();
  std::vector<char> east(nf, 0), westUses(nv, 0);
  for (std::size_t f = 0; f < nf; ++f)
  {
    double x = 0;
    for (int c = 0; c < 3; ++c)
      x += m.xyz[3 * static_cast<std::size_t>(m.tri[3 * f + static_cast<std::size_t>(c)])];
    east[f] = x >= 0;
    if (!east[f])
      for (int c = 0; c < 3; ++c)
        westUses[static_cast<std::size_t>(m.tri[3 * f + static_cast<std::size_t>(c)])] = 1;
  }
  meshmark::TriMesh out = m;
  std::vector<meshmark::Index> copyOf(nv, -1);
  std::vector<char> eastUses(nv, 0);
  for (std::size_t f = 0; f < nf; ++f)
    if (east[f])
      for (int c = 0; c < 3; ++c)
        eastUses[static_cast<std::size_t>(m.tri[3 * f + static_cast<std::size_t>(c)])] = 1;
  for (std::size_t v = 0; v < nv; ++v)
    if (westUses[v] && eastUses[v])
    {
      copyOf[v] = static_cast<meshmark::Index>(out.num_vertices());
      out.xyz.insert(out.xyz.end(), &m.xyz[3 * v], &m.xyz[3 * v] + 3);
      if (copies)
        copies->push_back(static_cast<meshmark::Index>(v));
    }
  for (std::size_t f = 0; f < nf; ++f)
    if (east[f])
      for (std::size_t c = 0; c < 3; ++c)
      {
        meshmark::Index& i = out.tri[3 * f + c];
        if (copyOf[static_cast<std::size_t>(i)] >= 0)
          i = copyOf[static_cast<std::size_t>(i)];
      }
  return out;
}
meshmark::TriMesh BumpyEllipsoid(int levels)
{
  meshmark::TriMesh m = meshmark::UnitIcosphere(levels);
  for (std::size_t i = 0; i < m.xyz.size() / 3; ++i)
  {
    double* p = &m.xyz[3 * i];
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double bump = 1 + 0.08 * std::sin(3 * p[0] / r) * std::cos(2 * p[1] / r);
    p[0] = bump * p[0] / r;
    p[1] = 0.8 * bump * p[1] / r;
    p[2] = 0.6 * bump * p[2] / r;
  }
  return m;
}

std::vector<std::uint8_t> KeyBits(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> b(n);
  for (auto& x : b)
    x = static_cast<std::uint8_t>(rng() & 1);
  return b;
}
} // namespace meshmark_test
