// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_cleaning.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <unordered_map>

namespace meshmark
{
namespace
{
struct UnionFind
{
  explicit UnionFind(std::size_t n)
    : Parent(n)
  {
    std::iota(Parent.begin(), Parent.end(), Index(0));
  }
  Index Find(Index x)
  {
    while (Parent[x] != x)
    {
      Parent[x] = Parent[Parent[x]];
      x = Parent[x];
    }
    return x;
  }
  void Unite(Index a, Index b)
  {
    a = Find(a);
    b = Find(b);
    if (a != b)
      Parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<Index> Parent;
};

// Counts faces whose sorted vertex list equals an earlier face's, marking them.
// Triangle-only fast path of MarkDuplicateFaces: sort (sorted corners, face).
std::vector<bool> MarkDuplicateTriangles(const Index* conn,
  std::size_t nf,
  const std::vector<bool>& skip)
{
  std::vector<std::array<Index, 4>> keys;
  keys.reserve(nf);
  for (std::size_t f = 0; f < nf; ++f)
  {
    if (skip[f])
      continue;
    std::array<Index, 4> k{ conn[3 * f], conn[3 * f + 1], conn[3 * f + 2], static_cast<Index>(f) };
    if (k[0] > k[1])
      std::swap(k[0], k[1]);
    if (k[1] > k[2])
      std::swap(k[1], k[2]);
    if (k[0] > k[1])
      std::swap(k[0], k[1]);
    keys.push_back(k);
  }
  std::sort(keys.begin(), keys.end());
  std::vector<bool> dup(nf, false);
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (keys[i][0] == keys[i - 1][0] && keys[i][1] == keys[i - 1][1] &&
        keys[i][2] == keys[i - 1][2])
      dup[static_cast<std::size_t>(keys[i][3])] = true;
  return dup;
}

std::vector<bool> MarkDuplicateFaces(const Index* offsets,
  const Index* conn,
  std::size_t nf,
  const std::vector<bool>& skip)
{
  bool allTriangles = true;
  for (std::size_t f = 0; f < nf && allTriangles; ++f)
    allTriangles = offsets[f + 1] - offsets[f] == 3 && offsets[f] == static_cast<Index>(3 * f);
  if (allTriangles)
    return MarkDuplicateTriangles(conn, nf, skip);
  std::vector<Index> sorted(conn, conn + (nf ? offsets[nf] : 0));
  for (std::size_t f = 0; f < nf; ++f)
    std::sort(sorted.begin() + offsets[f], sorted.begin() + offsets[f + 1]);
  std::vector<Index> order;
  order.reserve(nf);
  for (std::size_t f = 0; f < nf; ++f)
    if (!skip[f])
      order.push_back(static_cast<Index>(f));
  auto less = [&](Index a, Index b)
  {
    const bool r = std::lexicographical_compare(sorted.begin() + offsets[a],
      sorted.begin() + offsets[a + 1],
      sorted.begin() + offsets[b],
      sorted.begin() + offsets[b + 1]);
    if (r)
      return true;
    const bool r2 = std::lexicographical_compare(sorted.begin() + offsets[b],
      sorted.begin() + offsets[b + 1],
      sorted.begin() + offsets[a],
      sorted.begin() + offsets[a + 1]);
    return !r2 && a < b; // equal keys: earlier face first
  };
  std::sort(order.begin(), order.end(), less);
  std::vector<bool> dup(nf, false);
  for (std::size_t i = 1; i < order.size(); ++i)
  {
    const Index a = order[i - 1], b = order[i];
    if (std::equal(sorted.begin() + offsets[a],
          sorted.begin() + offsets[a + 1],
          sorted.begin() + offsets[b],
          sorted.begin() + offsets[b + 1]))
      dup[b] = true;
  }
  return dup;
}

bool IsDegenerate(const Index* begin, const Index* end)
{
  const std::size_t n = static_cast<std::size_t>(end - begin);
  if (n < 3)
    return true;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (begin[i] == begin[j])
        return true;
  return false;
}

void CheckIndices(const PolygonView& m)
{
  const std::size_t total = m.num_faces ? static_cast<std::size_t>(m.offsets[m.num_faces]) : 0;
  for (std::size_t k = 0; k < total; ++k)
    if (m.conn[k] < 0 || static_cast<std::size_t>(m.conn[k]) >= m.num_vertices)
      throw InputError("a face uses vertex " + std::to_string(m.conn[k]) + ", but there are only " +
                       std::to_string(m.num_vertices) + " vertices");
}
} // namespace

MeshReport ComputeMeshReport(const PolygonView& m)
{
  CheckIndices(m);
  MeshReport r;
  r.vertices = m.num_vertices;
  r.faces = m.num_faces;
  std::vector<bool> degenerate(m.num_faces, false);
  // Undirected edges as one integer each (smaller * nv + larger): sorting
  // integers is several times faster than sorting pairs.
  std::vector<std::uint64_t> edges;
  edges.reserve(m.num_faces ? static_cast<std::size_t>(m.offsets[m.num_faces]) : 0);
  const auto nv64 = static_cast<std::uint64_t>(m.num_vertices);
  std::vector<bool> used(m.num_vertices, false);
  UnionFind uf(m.num_vertices);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const Index *b = m.conn + m.offsets[f], *e = m.conn + m.offsets[f + 1];
    const std::size_t n = static_cast<std::size_t>(e - b);
    if (n != 3)
      ++r.non_triangles;
    if (IsDegenerate(b, e))
    {
      degenerate[f] = true;
      ++r.degenerate_faces;
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      used[b[i]] = true;
      const Index u = b[i], v = b[(i + 1) % n];
      uf.Unite(u, v);
      if (u != v)
        edges.push_back(static_cast<std::uint64_t>(std::min(u, v)) * nv64 +
                        static_cast<std::uint64_t>(std::max(u, v)));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i])
      ++j;
    const std::size_t count = j - i;
    if (count == 1)
      ++r.boundary_edges;
    else if (count > 2)
      ++r.nonmanifold_edges;
    i = j;
  }
  const auto dup = MarkDuplicateFaces(m.offsets, m.conn, m.num_faces, degenerate);
  r.duplicate_faces = static_cast<std::size_t>(std::count(dup.begin(), dup.end(), true));
  for (std::size_t v = 0; v < m.num_vertices; ++v)
  {
    if (!used[v])
      ++r.unreferenced_vertices;
    else if (uf.Find(static_cast<Index>(v)) == static_cast<Index>(v))
      ++r.components;
  }
  r.closed = r.faces > 0 && r.boundary_edges == 0 && r.nonmanifold_edges == 0;
  return r;
}

SanitizeResult SanitizeMesh(const PolygonView& m, const SanitizeOptions& opt)
{
  CheckIndices(m);
  for (std::size_t i = 0; i < 3 * m.num_vertices; ++i)
    if (!std::isfinite(m.xyz[i]))
      throw InputError("vertex " + std::to_string(i / 3) + " has a non-finite coordinate (" +
                       std::to_string(m.xyz[i]) + ")");

  // Vertex representatives after optional merging.
  std::vector<Index> rep(m.num_vertices);
  std::iota(rep.begin(), rep.end(), Index(0));
  SanitizeResult res;
  if (opt.merge_points)
  {
    const double cell = opt.merge_tolerance > 0 ? opt.merge_tolerance : 0;
    struct KeyHash
    {
      std::size_t operator()(const std::array<double, 3>& k) const
      {
        std::size_t h = 1469598103934665603ull;
        for (double d : k)
        {
          std::uint64_t bits;
          std::memcpy(&bits, &d, sizeof bits);
          h = (h ^ bits) * 1099511628211ull;
        }
        return h;
      }
    };
    std::unordered_map<std::array<double, 3>, Index, KeyHash> first;
    first.reserve(m.num_vertices);
    for (std::size_t v = 0; v < m.num_vertices; ++v)
    {
      std::array<double, 3> k{ m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2] };
      if (cell > 0)
        for (double& c : k)
          c = std::floor(c / cell);
      for (double& c : k)
        if (c == 0)
          c = 0; // -0 and +0 are the same point
      auto it = first.emplace(k, static_cast<Index>(v));
      if (!it.second)
      {
        rep[v] = it.first->second;
        ++res.vertices_merged;
      }
    }
  }

  // Triangulate with representatives, dropping degenerate triangles.
  std::vector<Index> tri;
  std::vector<Index> src;
  tri.reserve(3 * m.num_faces);
  src.reserve(m.num_faces);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const Index *b = m.conn + m.offsets[f], *e = m.conn + m.offsets[f + 1];
    const std::size_t n = static_cast<std::size_t>(e - b);
    if (n > 3)
      ++res.polygons_triangulated;
    if (n < 3)
    {
      ++res.degenerate_removed;
      continue;
    }
    for (std::size_t i = 1; i + 1 < n; ++i)
    {
      const Index a = rep[b[0]], c = rep[b[i]], d = rep[b[i + 1]];
      if (a == c || c == d || a == d)
      {
        ++res.degenerate_removed;
        continue;
      }
      tri.insert(tri.end(), { a, c, d });
      src.push_back(static_cast<Index>(f));
    }
  }

  // Duplicates among the triangles.
  std::size_t nt = src.size();
  std::vector<bool> keep(nt, true);
  if (opt.drop_duplicates && nt > 0)
  {
    std::vector<Index> offs(nt + 1);
    for (std::size_t t = 0; t <= nt; ++t)
      offs[t] = static_cast<Index>(3 * t);
    const auto dup = MarkDuplicateFaces(offs.data(), tri.data(), nt, std::vector<bool>(nt, false));
    for (std::size_t t = 0; t < nt; ++t)
      if (dup[t])
      {
        keep[t] = false;
        ++res.duplicates_removed;
      }
  }

  // Compact the vertices: keep referenced ones, in their original order.
  std::vector<Index> newIndex(m.num_vertices, -1);
  for (std::size_t t = 0; t < nt; ++t)
    if (keep[t])
      for (int c = 0; c < 3; ++c)
        newIndex[tri[3 * t + c]] = 0;
  for (std::size_t v = 0; v < m.num_vertices; ++v)
  {
    if (newIndex[v] == 0)
    {
      newIndex[v] = static_cast<Index>(res.vertex_source.size());
      res.vertex_source.push_back(static_cast<Index>(v));
    }
    else if (rep[v] == static_cast<Index>(v))
      ++res.unreferenced_removed;
  }
  // Every input vertex's output vertex (through its representative when
  // merged), or -1 when dropped.
  res.vertex_target.resize(m.num_vertices);
  for (std::size_t v = 0; v < m.num_vertices; ++v)
    res.vertex_target[v] = newIndex[static_cast<std::size_t>(rep[v])];
  res.tri.reserve(3 * nt);
  res.face_source.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (!keep[t])
      continue;
    for (int c = 0; c < 3; ++c)
      res.tri.push_back(newIndex[tri[3 * t + c]]);
    res.face_source.push_back(src[t]);
  }
  return res;
}
} // namespace meshmark
