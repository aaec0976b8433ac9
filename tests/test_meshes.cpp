// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_meshes.h"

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
} // namespace meshmark_test
