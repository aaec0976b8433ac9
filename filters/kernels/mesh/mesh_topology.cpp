// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/mesh_topology.h"

#include "mesh/vec3.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace meshmark
{
namespace
{
// Counting sort of n keys in [0, buckets): CSR offsets (buckets + 1).
template<class Key>
std::vector<Index> Offsets(std::size_t buckets, std::size_t n, Key key)
{
  std::vector<Index> start(buckets + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    ++start[static_cast<std::size_t>(key(i)) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  return start;
}

Index Other(const Index* tri, std::size_t c)
{
  return tri[c - c % 3 + (c + 1) % 3];
}
} // namespace

VertexCorners BuildVertexCorners(const TriMeshView& m)
{
  VertexCorners vc;
  const std::size_t nc = 3 * m.num_faces;
  vc.start = Offsets(m.num_vertices, nc, [&](std::size_t c) { return m.tri[c]; });
  vc.corner.resize(nc);
  std::vector<Index> fill(vc.start.begin(), vc.start.end() - 1);
  for (std::size_t f = 0; f < m.num_faces; ++f)
    for (int k = 0; k < 3; ++k)
    {
      const Index v = m.tri[3 * f + k];
      int first = 0;
      while (m.tri[3 * f + first] != v)
        ++first;
      vc.corner[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] =
        static_cast<Index>(3 * f + static_cast<std::size_t>(first));
    }
  return vc;
}

VertexAdjacency BuildVertexAdjacency(const TriMeshView& m)
{
  // Both directions of every face edge, bucketed by their first vertex;
  // each bucket sorted and made unique.
  const std::size_t nc = 3 * m.num_faces;
  const std::vector<Index> start = Offsets(m.num_vertices,
    2 * nc,
    [&](std::size_t i) { return i < nc ? m.tri[i] : Other(m.tri, i - nc); });
  std::vector<Index> to(2 * nc);
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (std::size_t c = 0; c < nc; ++c)
  {
    const Index a = m.tri[c], b = Other(m.tri, c);
    to[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = b;
    to[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = a;
  }
  VertexAdjacency adj;
  adj.start.assign(m.num_vertices + 1, 0);
  adj.neighbours.reserve(2 * nc);
  for (std::size_t v = 0; v < m.num_vertices; ++v)
  {
    const auto first = to.begin() + start[v], last = to.begin() + start[v + 1];
    std::sort(first, last);
    adj.neighbours.insert(adj.neighbours.end(), first, std::unique(first, last));
    adj.start[v + 1] = adj.neighbours.size();
  }
  return adj;
}

std::vector<Index> BuildFaceAcross(const TriMeshView& m)
{
  // The face edges grouped by their smaller vertex (a counting sort), then
  // matched within each group by the larger.
  const std::size_t nc = 3 * m.num_faces;
  const std::vector<Index> start =
    Offsets(m.num_vertices, nc, [&](std::size_t c) { return std::min(m.tri[c], Other(m.tri, c)); });
  std::vector<std::pair<Index, Index>> byLow(nc); // (larger vertex, face edge)
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (std::size_t c = 0; c < nc; ++c)
  {
    const Index a = m.tri[c], b = Other(m.tri, c);
    byLow[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] = {
      std::max(a, b), static_cast<Index>(c)
    };
  }
  std::vector<Index> across(nc, -1);
  for (std::size_t u = 0; u < m.num_vertices; ++u)
  {
    const auto first = byLow.begin() + start[u], last = byLow.begin() + start[u + 1];
    std::sort(first, last);
    for (auto i = first; i != last;)
    {
      auto j = i;
      while (j != last && j->first == i->first)
        ++j;
      const Index f = i->second / 3;
      if (j - i == 2 && (i + 1)->second / 3 != f)
      {
        across[static_cast<std::size_t>(i->second)] = (i + 1)->second / 3;
        across[static_cast<std::size_t>((i + 1)->second)] = f;
      }
      i = j;
    }
  }
  return across;
}

FaceNeighbours BuildFaceNeighbours(const TriMeshView& m)
{
  const std::vector<Index> across = BuildFaceAcross(m);
  const auto n = static_cast<std::uint64_t>(m.num_vertices);
  FaceNeighbours adj;
  adj.face.assign(3 * m.num_faces, -1);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    std::pair<std::uint64_t, Index> e[3];
    int k = 0;
    for (std::size_t c = 3 * f; c < 3 * f + 3; ++c)
      if (across[c] >= 0)
      {
        const auto a = static_cast<std::uint64_t>(m.tri[c]);
        const auto b = static_cast<std::uint64_t>(Other(m.tri, c));
        e[k++] = { std::min(a, b) * n + std::max(a, b), across[c] };
      }
    std::sort(e, e + k);
    for (int i = 0; i < k; ++i)
      adj.face[3 * f + static_cast<std::size_t>(i)] = e[i].second;
  }
  return adj;
}

double MeanEdgeLength(const TriMeshView& m)
{
  double s = 0;
  for (std::size_t f = 0; f < m.num_faces; ++f)
    for (int k = 0; k < 3; ++k)
    {
      const double* a = m.xyz + 3 * m.tri[3 * f + k];
      const double* b = m.xyz + 3 * m.tri[3 * f + (k + 1) % 3];
      s += std::sqrt(Dist2(a, b));
    }
  return m.num_faces ? s / static_cast<double>(3 * m.num_faces) : 0.0;
}
} // namespace meshmark
