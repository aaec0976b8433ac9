// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh cleaning (mesh/mesh_cleaning.h): defects counted, vertices merged and welded.
#include "formats/mesh_readers.h"
#include "mesh/mesh_cleaning.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

using namespace meshmark;

TEST(MeshCleaning, ReportCountsEveryDefect)
{
  // Two triangles forming a square, one duplicate, one degenerate, an
  // unreferenced vertex, and a quad elsewhere.
  PolygonMesh m;
  m.xyz = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 9, 9, 9, 5, 0, 0, 6, 0, 0, 6, 1, 0, 5, 1, 0 };
  auto add = [&](std::initializer_list<Index> f)
  {
    m.conn.insert(m.conn.end(), f);
    m.offsets.push_back(static_cast<Index>(m.conn.size()));
  };
  add({ 0, 1, 2 });
  add({ 0, 2, 3 });
  add({ 2, 1, 0 }); // duplicate of the first (same vertex set)
  add({ 0, 0, 1 }); // degenerate
  add({ 5, 6, 7, 8 });
  const PolygonView v{
    m.xyz.data(), m.num_vertices(), m.offsets.data(), m.conn.data(), m.num_faces()
  };
  const MeshReport r = ComputeMeshReport(v);
  EXPECT_EQ(r.vertices, 9u);
  EXPECT_EQ(r.faces, 5u);
  EXPECT_EQ(r.non_triangles, 1u);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_FALSE(r.closed);
  // Edge 0-1 is used by faces 1, 3 and the degenerate one's (0,1) edge.
  EXPECT_GE(r.nonmanifold_edges, 1u);

  const SanitizeResult s = SanitizeMesh(v, SanitizeOptions{});
  EXPECT_EQ(s.tri.size() / 3, 4u); // 2 triangles + the quad as 2
  EXPECT_EQ(s.duplicates_removed, 1u);
  EXPECT_EQ(s.degenerate_removed, 1u);
  EXPECT_EQ(s.unreferenced_removed, 1u);
  EXPECT_EQ(s.vertex_source.size(), 8u);
  EXPECT_EQ(s.polygons_triangulated, 1u);
}

TEST(MeshCleaning, MergesCoincidentVerticesOnRequest)
{
  PolygonMesh m;
  // Two triangles of a square that share no vertex index: 3 and 5 repeat
  // the coordinates of 1 and 2.
  m.xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 };
  m.conn = { 0, 1, 2, 3, 4, 5 };
  m.offsets = { 0, 3, 6 };
  const PolygonView v{ m.xyz.data(), 6, m.offsets.data(), m.conn.data(), 2 };
  EXPECT_EQ(ComputeMeshReport(v).components, 2u);
  EXPECT_EQ(ComputeMeshReport(v).coincident_vertices, 2u);
  SanitizeOptions o;
  o.merge_points = true;
  const SanitizeResult s = SanitizeMesh(v, o);
  EXPECT_EQ(s.vertices_merged, 2u);
  EXPECT_EQ(s.vertex_source.size(), 4u);
  std::vector<Index> offs = { 0, 3, 6 };
  const MeshReport r = ComputeMeshReport({ nullptr, 4, offs.data(), s.tri.data(), 2 });
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.boundary_edges, 4u);
}

TEST(MeshCleaning, WeldsCoincidentVerticesOfATriangleMesh)
{
  // The square of two triangles above, in two pieces: vertices 3 and 5
  // repeat 1 and 2, and 6 (-0, 0, 0) repeats 0. The representatives are the
  // first vertex at each position; the weld has 4 vertices, keeps both
  // triangles and drops the one made degenerate (6, 0, 1).
  const std::vector<double> xyz = {
    0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -0.0, 0, 0
  };
  std::size_t merged = 0;
  EXPECT_EQ(CoincidentRepresentatives(xyz.data(), 7, 0, &merged),
    (std::vector<Index>{ 0, 1, 2, 1, 4, 2, 0 }));
  EXPECT_EQ(merged, 3u);
  const std::vector<Index> tri = { 0, 1, 2, 3, 4, 5, 6, 0, 1 };
  std::vector<Index> target;
  const TriMesh w = WeldCoincident({ xyz.data(), 7, tri.data(), 3 }, &target);
  EXPECT_EQ(w.num_vertices(), 4u);
  EXPECT_EQ(w.tri, (std::vector<Index>{ 0, 1, 2, 1, 3, 2 }));
  EXPECT_EQ(target, (std::vector<Index>{ 0, 1, 2, 1, 3, 2, 0 }));
  // Within a tolerance: cells of that side.
  const std::vector<double> near = { 0.01, 0, 0, 0.02, 0, 0, 0.5, 0, 0 };
  EXPECT_EQ(CoincidentRepresentatives(near.data(), 3, 0.1), (std::vector<Index>{ 0, 0, 2 }));
  EXPECT_EQ(CoincidentRepresentatives(near.data(), 3), (std::vector<Index>{ 0, 1, 2 }));
}

// The grouped counting of edges and duplicate faces against a direct
// count with std::map, on random polygon soups with many repeats: small
// vertex ranges make duplicate faces, degenerate faces, non-manifold edges
// and unreferenced vertices common.
TEST(MeshCleaning, ReportAndDuplicatesMatchADirectCount)
{
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial)
  {
    const std::size_t nv = 3 + rng() % 12, nf = rng() % 40;
    const bool triangles = trial % 2 == 0;
    std::vector<double> xyz(3 * nv);
    for (auto& c : xyz)
      c = static_cast<double>(rng() % 3); // coincident points for merging
    std::vector<Index> offs{ 0 }, conn;
    for (std::size_t f = 0; f < nf; ++f)
    {
      const std::size_t n = triangles ? 3 : 1 + rng() % 5;
      for (std::size_t k = 0; k < n; ++k)
        conn.push_back(static_cast<Index>(rng() % nv));
      offs.push_back(static_cast<Index>(conn.size()));
    }
    const PolygonView v{ xyz.data(), nv, offs.data(), conn.data(), nf };
    const MeshReport r = ComputeMeshReport(v);

    std::map<std::pair<Index, Index>, int> edges;
    std::set<std::vector<Index>> seen;
    std::size_t degenerate = 0, duplicates = 0, boundary = 0, nonmanifold = 0;
    std::vector<bool> used(nv, false);
    for (std::size_t f = 0; f < nf; ++f)
    {
      std::vector<Index> c(conn.begin() + offs[f], conn.begin() + offs[f + 1]);
      for (std::size_t i = 0; i < c.size(); ++i)
      {
        used[static_cast<std::size_t>(c[i])] = true;
        const Index a = c[i], b = c[(i + 1) % c.size()];
        if (a != b)
          ++edges[{ std::min(a, b), std::max(a, b) }];
      }
      std::vector<Index> sorted = c;
      std::sort(sorted.begin(), sorted.end());
      if (sorted.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      {
        ++degenerate;
        continue;
      }
      if (!seen.insert(sorted).second)
        ++duplicates;
    }
    for (const auto& e : edges)
    {
      boundary += e.second == 1;
      nonmanifold += e.second > 2;
    }
    ASSERT_EQ(r.degenerate_faces, degenerate) << trial;
    ASSERT_EQ(r.duplicate_faces, duplicates) << trial;
    ASSERT_EQ(r.boundary_edges, boundary) << trial;
    ASSERT_EQ(r.nonmanifold_edges, nonmanifold) << trial;
    ASSERT_EQ(r.unreferenced_vertices,
      static_cast<std::size_t>(std::count(used.begin(), used.end(), false)))
      << trial;

    // The clean-up keeps exactly the first triangle of every vertex set.
    for (const bool merge : { false, true })
    {
      SanitizeOptions o;
      o.merge_points = merge;
      const SanitizeResult s = SanitizeMesh(v, o);
      std::set<std::vector<Index>> kept;
      for (std::size_t t = 0; t < s.tri.size() / 3; ++t)
      {
        std::vector<Index> k(s.tri.begin() + static_cast<std::ptrdiff_t>(3 * t),
          s.tri.begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
        std::sort(k.begin(), k.end());
        ASSERT_TRUE(std::adjacent_find(k.begin(), k.end()) == k.end()) << trial;
        ASSERT_TRUE(kept.insert(k).second) << trial << ": a duplicate was kept";
      }
      if (triangles && !merge)
        ASSERT_EQ(kept.size(), nf - degenerate - duplicates) << trial;
      ASSERT_TRUE(std::is_sorted(s.face_source.begin(), s.face_source.end())) << trial;
    }
  }
}

TEST(MeshCleaning, RejectsNonFiniteCoordinates)
{
  std::vector<double> xyz = { 0, 0, 0, NAN, 0, 0, 0, 1, 0 };
  std::vector<Index> conn = { 0, 1, 2 }, offs = { 0, 3 };
  EXPECT_THROW(SanitizeMesh({ xyz.data(), 3, offs.data(), conn.data(), 1 }, {}), InputError);
}
