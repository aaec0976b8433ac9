// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_adjacency.h"

#include <algorithm>
#include <cstdint>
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

std::vector<std::vector<Index>> BuildFaceNeighbours(const TriMeshView& m)
{
  const std::size_t nf = m.num_faces;
  // Undirected edges (as one key) -> faces, sorted so that a shared edge's
  // faces are adjacent.
  std::vector<std::pair<std::uint64_t, Index>> edges;
  edges.reserve(3 * nf);
  const auto n = static_cast<std::uint64_t>(m.num_vertices);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
    {
      const auto a = static_cast<std::uint64_t>(m.tri[3 * f + k]);
      const auto b = static_cast<std::uint64_t>(m.tri[3 * f + (k + 1) % 3]);
      edges.push_back({ std::min(a, b) * n + std::max(a, b), static_cast<Index>(f) });
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<Index>> adj(nf);
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first)
      ++j;
    if (j - i == 2 && edges[i].second != edges[i + 1].second)
    {
      adj[static_cast<std::size_t>(edges[i].second)].push_back(edges[i + 1].second);
      adj[static_cast<std::size_t>(edges[i + 1].second)].push_back(edges[i].second);
    }
    i = j;
  }
  return adj;
}
} // namespace meshmark
