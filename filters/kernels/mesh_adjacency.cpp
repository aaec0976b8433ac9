// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_adjacency.h"

#include <algorithm>
#include <numeric>

namespace meshmark
{
VertexAdjacency BuildVertexAdjacency(const TriMeshView& m)
{
  std::vector<std::pair<Index, Index>> e;
  e.reserve(6 * m.num_faces);
  for (std::size_t f = 0; f < m.num_faces; ++f)
    for (int k = 0; k < 3; ++k)
    {
      const Index a = m.tri[3 * f + k], b = m.tri[3 * f + (k + 1) % 3];
      e.emplace_back(a, b);
      e.emplace_back(b, a);
    }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  VertexAdjacency adj;
  adj.start.assign(m.num_vertices + 1, 0);
  for (const auto& x : e)
    ++adj.start[static_cast<std::size_t>(x.first) + 1];
  std::partial_sum(adj.start.begin(), adj.start.end(), adj.start.begin());
  adj.neighbours.resize(e.size());
  for (std::size_t i = 0; i < e.size(); ++i)
    adj.neighbours[i] = e[i].second;
  return adj;
}
} // namespace meshmark
