// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh/mesh_cleaning.h"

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

// Items grouped by an integer key in [0, num_keys), in the order they were
// added within each key (a counting sort): the items of key k are
// [Begin(k), End(k)). Filled in two passes over the same data: Count(k) for
// every item, EndCounting(), then Place(k, item) in the same order. Items
// are 32-bit: the read limits keep meshes far below 2^32 corners.
class Buckets
{
public:
  explicit Buckets(std::size_t num_keys)
    : Start(num_keys + 1, 0)
  {
    if (num_keys >= kMax)
      throw InputError("too many vertices to sanitize (" + std::to_string(num_keys) + ")");
  }
  void Count(Index key) { ++Start[static_cast<std::size_t>(key) + 1]; }
  void EndCounting()
  {
    std::uint64_t total = 0;
    for (std::size_t k = 1; k < Start.size(); ++k)
    {
      total += Start[k];
      if (total >= kMax)
        throw InputError("too many corners to sanitize (" + std::to_string(total) + ")");
      Start[k] = total;
    }
    Item.resize(Start.back());
    Next.assign(Start.begin(), Start.end() - 1);
  }
  void Place(Index key, Index item)
  {
    Item[Next[static_cast<std::size_t>(key)]++] = static_cast<std::uint32_t>(item);
  }
  std::size_t NumKeys() const { return Start.size() - 1; }
  std::uint32_t* Begin(std::size_t k) { return Item.data() + Start[k]; }
  std::uint32_t* End(std::size_t k) { return Item.data() + Start[k + 1]; }

private:
  static constexpr std::uint64_t kMax = 0xffffffffu;
  std::vector<std::uint64_t> Start;
  std::vector<std::uint64_t> Next;
  std::vector<std::uint32_t> Item;
};

// The faces taking part (take(f)), grouped by their smallest corner.
template<class Take, class MinCorner>
Buckets GroupByMinCorner(std::size_t nv, std::size_t nf, Take take, MinCorner minCorner)
{
  Buckets g(nv);
  if (nf >= 0xffffffffu)
    throw InputError("too many faces to sanitize (" + std::to_string(nf) + ")");
  for (std::size_t f = 0; f < nf; ++f)
    if (take(f))
      g.Count(minCorner(f));
  g.EndCounting();
  for (std::size_t f = 0; f < nf; ++f)
    if (take(f))
      g.Place(minCorner(f), static_cast<Index>(f));
  return g;
}

// Marks every triangle (3 corners each in tri) with the vertex set of a
// triangle of smaller index; triangles with skip[t] take no part. Grouped by
// the smallest corner, then each group sorted: linear time but for the
// logarithm of the largest group.
std::vector<bool> MarkDuplicateTriangles(const Index* tri,
  std::size_t nv,
  std::size_t nt,
  const std::vector<bool>& skip)
{
  auto groups = GroupByMinCorner(
    nv,
    nt,
    [&](std::size_t t) { return !skip[t]; },
    [&](std::size_t t) {
      return std::min({ tri[3 * t], tri[3 * t + 1], tri[3 * t + 2] });
    });
  std::vector<bool> dup(nt, false);
  std::vector<std::array<Index, 3>> keys; // (middle corner, largest corner, triangle)
  for (std::size_t k = 0; k < groups.NumKeys(); ++k)
  {
    if (groups.End(k) - groups.Begin(k) < 2)
      continue;
    keys.clear();
    for (const std::uint32_t* it = groups.Begin(k); it != groups.End(k); ++it)
    {
      const Index* c = tri + 3 * static_cast<std::size_t>(*it);
      Index x = c[0], y = c[1], z = c[2];
      if (x > y)
        std::swap(x, y);
      if (y > z)
        std::swap(y, z);
      if (x > y)
        std::swap(x, y);
      keys.push_back({ y, z, static_cast<Index>(*it) });
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i][0] == keys[i - 1][0] && keys[i][1] == keys[i - 1][1])
        dup[static_cast<std::size_t>(keys[i][2])] = true;
  }
  return dup;
}

// The same for polygons of any size: a face is a duplicate when its sorted
// corner list equals that of a face of smaller index. Empty faces and faces
// with skip[f] take no part.
std::vector<bool> MarkDuplicateFaces(const Index* offsets,
  const Index* conn,
  std::size_t nv,
  std::size_t nf,
  const std::vector<bool>& skip)
{
  bool allTriangles = true;
  for (std::size_t f = 0; f < nf && allTriangles; ++f)
    allTriangles = offsets[f + 1] - offsets[f] == 3 && offsets[f] == static_cast<Index>(3 * f);
  if (allTriangles)
    return MarkDuplicateTriangles(conn, nv, nf, skip);
  auto groups = GroupByMinCorner(
    nv,
    nf,
    [&](std::size_t f) { return !skip[f] && offsets[f + 1] > offsets[f]; },
    [&](std::size_t f) { return *std::min_element(conn + offsets[f], conn + offsets[f + 1]); });
  std::vector<Index> sorted(conn, conn + (nf ? offsets[nf] : 0));
  for (std::size_t f = 0; f < nf; ++f)
    std::sort(sorted.begin() + offsets[f], sorted.begin() + offsets[f + 1]);
  const auto same = [&](std::uint32_t a, std::uint32_t b)
  {
    return std::equal(sorted.begin() + offsets[a],
      sorted.begin() + offsets[a + 1],
      sorted.begin() + offsets[b],
      sorted.begin() + offsets[b + 1]);
  };
  const auto less = [&](std::uint32_t a, std::uint32_t b)
  {
    if (std::lexicographical_compare(sorted.begin() + offsets[a],
          sorted.begin() + offsets[a + 1],
          sorted.begin() + offsets[b],
          sorted.begin() + offsets[b + 1]))
      return true;
    return a < b && same(a, b); // equal keys: earlier face first
  };
  std::vector<bool> dup(nf, false);
  for (std::size_t k = 0; k < groups.NumKeys(); ++k)
  {
    if (groups.End(k) - groups.Begin(k) < 2)
      continue;
    std::sort(groups.Begin(k), groups.End(k), less);
    for (const std::uint32_t* it = groups.Begin(k) + 1; it != groups.End(k); ++it)
      if (same(it[-1], it[0]))
        dup[it[0]] = true;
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
  std::vector<bool> used(m.num_vertices, false);
  UnionFind uf(m.num_vertices);
  // Undirected edges grouped by their smaller vertex, then counted within
  // each group.
  Buckets edges(m.num_vertices);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const Index *b = m.conn + m.offsets[f], *e = m.conn + m.offsets[f + 1];
    const std::size_t n = static_cast<std::size_t>(e - b);
    for (std::size_t i = 0; i < n; ++i)
      if (b[i] != b[(i + 1) % n])
        edges.Count(std::min(b[i], b[(i + 1) % n]));
  }
  edges.EndCounting();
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
        edges.Place(std::min(u, v), std::max(u, v));
    }
  }
  for (std::size_t u = 0; u < edges.NumKeys(); ++u)
  {
    std::uint32_t *first = edges.Begin(u), *last = edges.End(u);
    std::sort(first, last);
    for (std::uint32_t* i = first; i != last;)
    {
      std::uint32_t* j = i;
      while (j != last && *j == *i)
        ++j;
      const std::ptrdiff_t count = j - i;
      if (count == 1)
        ++r.boundary_edges;
      else if (count > 2)
        ++r.nonmanifold_edges;
      i = j;
    }
  }
  const auto dup = MarkDuplicateFaces(m.offsets, m.conn, m.num_vertices, m.num_faces, degenerate);
  r.duplicate_faces = static_cast<std::size_t>(std::count(dup.begin(), dup.end(), true));
  for (std::size_t v = 0; v < m.num_vertices; ++v)
  {
    if (!used[v])
      ++r.unreferenced_vertices;
    else if (uf.Find(static_cast<Index>(v)) == static_cast<Index>(v))
      ++r.components;
  }
  r.closed = r.faces > 0 && r.boundary_edges == 0 && r.nonmanifold_edges == 0;
  if (m.xyz)
    CoincidentRepresentatives(m.xyz, m.num_vertices, 0, &r.coincident_vertices);
  return r;
}

std::vector<Index> CoincidentRepresentatives(const double* xyz,
  std::size_t num_vertices,
  double tolerance,
  std::size_t* merged)
{
  std::vector<Index> rep(num_vertices);
  std::iota(rep.begin(), rep.end(), Index(0));
  std::size_t count = 0;
  const double cell = tolerance > 0 ? tolerance : 0;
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
  first.reserve(num_vertices);
  for (std::size_t v = 0; v < num_vertices; ++v)
  {
    std::array<double, 3> k{ xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2] };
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
      ++count;
    }
  }
  if (merged)
    *merged += count;
  return rep;
}

SeamGaps MeasureSeamGaps(const double* before, const double* after, std::size_t n)
{
  SeamGaps g;
  const std::vector<Index> rep = CoincidentRepresentatives(before, n, 0, &g.coincident);
  double widest = 0;
  for (std::size_t v = 0; v < n; ++v)
  {
    const auto r = static_cast<std::size_t>(rep[v]);
    if (r == v)
      continue;
    double e = 0;
    for (std::size_t k = 0; k < 3; ++k)
      e += (after[3 * v + k] - after[3 * r + k]) * (after[3 * v + k] - after[3 * r + k]);
    if (e > 0)
      ++g.opened;
    widest = std::max(widest, e);
  }
  g.widest = std::sqrt(widest);
  return g;
}

TriMesh WeldCoincident(const TriMeshView& m, std::vector<Index>* target)
{
  std::vector<Index> offsets(m.num_faces + 1);
  for (std::size_t f = 0; f <= m.num_faces; ++f)
    offsets[f] = static_cast<Index>(3 * f);
  const PolygonView pv{ m.xyz, m.num_vertices, offsets.data(), m.tri, m.num_faces };
  SanitizeOptions o;
  o.merge_points = true;
  o.drop_duplicates = false;
  SanitizeResult r = SanitizeMesh(pv, o);
  TriMesh w;
  w.xyz.resize(3 * r.vertex_source.size());
  for (std::size_t v = 0; v < r.vertex_source.size(); ++v)
    for (std::size_t k = 0; k < 3; ++k)
      w.xyz[3 * v + k] = m.xyz[3 * static_cast<std::size_t>(r.vertex_source[v]) + k];
  w.tri = std::move(r.tri);
  if (target)
    *target = std::move(r.vertex_target);
  return w;
}

SanitizeResult SanitizeMesh(const PolygonView& m, const SanitizeOptions& opt)
{
  CheckIndices(m);
  for (std::size_t i = 0; i < 3 * m.num_vertices; ++i)
    if (!std::isfinite(m.xyz[i]))
      throw InputError("vertex " + std::to_string(i / 3) + " has a non-finite coordinate (" +
                       std::to_string(m.xyz[i]) + ")");

  // Vertex representatives after optional merging.
  SanitizeResult res;
  std::vector<Index> rep;
  if (opt.merge_points)
    rep =
      CoincidentRepresentatives(m.xyz, m.num_vertices, opt.merge_tolerance, &res.vertices_merged);
  else
  {
    rep.resize(m.num_vertices);
    std::iota(rep.begin(), rep.end(), Index(0));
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
      tri.push_back(a);
      tri.push_back(c);
      tri.push_back(d);
      src.push_back(static_cast<Index>(f));
    }
  }

  // Duplicates among the triangles.
  const std::size_t nt = src.size();
  std::vector<bool> keep(nt, true);
  if (opt.drop_duplicates && nt > 0)
  {
    const auto dup =
      MarkDuplicateTriangles(tri.data(), m.num_vertices, nt, std::vector<bool>(nt, false));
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
  res.vertex_source.reserve(m.num_vertices);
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
  // The kept triangles in output numbering, compacted in place.
  std::size_t out = 0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (!keep[t])
      continue;
    for (std::size_t c = 0; c < 3; ++c)
      tri[3 * out + c] = newIndex[tri[3 * t + c]];
    src[out++] = src[t];
  }
  tri.resize(3 * out);
  src.resize(out);
  res.tri = std::move(tri);
  res.face_source = std::move(src);
  return res;
}
} // namespace meshmark
