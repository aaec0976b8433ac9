// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh topology (mesh/mesh_topology.h) against direct counts on random triangles.
#include "formats/mesh_readers.h"
#include "geometry/mesh_geometry.h"
#include "geometry/volume_moments.h"
#include "mesh/mesh_topology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

using namespace meshmark;

namespace
{
// nf triangles of three distinct vertices each over nv vertices, drawn at
// random: boundaries, non-manifold and repeated edges, both orientations.
std::vector<Index> RandomTriangles(std::mt19937& rng, std::size_t nv, std::size_t nf)
{
  std::vector<Index> tri;
  for (std::size_t f = 0; f < nf; ++f)
  {
    Index a = rng() % nv, b = rng() % nv, c = rng() % nv;
    while (b == a)
      b = rng() % nv;
    while (c == a || c == b)
      c = rng() % nv;
    tri.insert(tri.end(), { a, b, c });
  }
  return tri;
}
} // namespace

TEST(MomentTopology, OpenEdgesMatchADirectCount)
{
  // Random triangles over few vertices: open edges, repeated directed
  // edges and inconsistent orientations, against a map of directed edges.
  std::mt19937 rng(11);
  for (int round = 0; round < 50; ++round)
  {
    const std::size_t nv = 4 + rng() % 12, nf = 1 + rng() % 30;
    const std::vector<Index> tri = RandomTriangles(rng, nv, nf);
    const std::vector<double> xyz(3 * nv, 0.0);
    const TriMeshView m{ xyz.data(), nv, tri.data(), nf };
    std::map<std::pair<Index, Index>, int> count;
    for (std::size_t k = 0; k < tri.size(); ++k)
      ++count[{ tri[k], tri[k - k % 3 + (k % 3 + 1) % 3] }];
    std::vector<std::pair<Index, Index>> open;
    bool duplicated = false;
    for (const auto& [e, n] : count)
    {
      duplicated = duplicated || n > 1;
      if (!count.count({ e.second, e.first }))
        open.insert(open.end(), static_cast<std::size_t>(n), e);
    }
    const MomentTopology t = AnalyseMomentTopology(m);
    EXPECT_EQ(t.open_edges, open) << round;
    EXPECT_EQ(t.duplicated, duplicated) << round;
    EXPECT_EQ(IsClosedOriented(m), open.empty() && !duplicated) << round;
  }
  const std::vector<double> xyz(9, 0.0);
  const std::vector<Index> bad = { 0, 1, 5 };
  EXPECT_THROW(
    AnalyseMomentTopology(TriMeshView{ xyz.data(), 3, bad.data(), 1 }), std::invalid_argument);
}

TEST(MeshTopology, TablesMatchADirectCount)
{
  // Random triangles over few vertices (boundaries, non-manifold edges,
  // faces sharing two edges), against maps built straight from the faces.
  std::mt19937 rng(5);
  for (int round = 0; round < 50; ++round)
  {
    const std::size_t nv = 4 + rng() % 10, nf = 1 + rng() % 25;
    const std::vector<Index> tri = RandomTriangles(rng, nv, nf);
    std::vector<double> xyz(3 * nv);
    for (auto& x : xyz)
      x = static_cast<double>(rng() % 1000) / 100.0;
    const TriMeshView m{ xyz.data(), nv, tri.data(), nf };

    const VertexCorners vc = BuildVertexCorners(m);
    ASSERT_EQ(vc.start.size(), nv + 1);
    for (std::size_t v = 0; v < nv; ++v)
    {
      std::vector<Index> want;
      for (std::size_t c = 0; c < 3 * nf; ++c)
        if (tri[c] == static_cast<Index>(v))
          want.push_back(static_cast<Index>(c));
      EXPECT_EQ(
        std::vector<Index>(vc.corner.begin() + vc.Begin(v), vc.corner.begin() + vc.End(v)), want)
        << round << " " << v;
    }

    const VertexAdjacency adj = BuildVertexAdjacency(m);
    std::vector<std::set<Index>> nb(nv);
    for (std::size_t c = 0; c < 3 * nf; ++c)
    {
      const Index a = tri[c], b = tri[c - c % 3 + (c + 1) % 3];
      nb[static_cast<std::size_t>(a)].insert(b);
      nb[static_cast<std::size_t>(b)].insert(a);
    }
    for (std::size_t v = 0; v < nv; ++v)
      EXPECT_EQ(std::vector<Index>(adj.neighbours.begin() + static_cast<long>(adj.start[v]),
                  adj.neighbours.begin() + static_cast<long>(adj.start[v + 1])),
        std::vector<Index>(nb[v].begin(), nb[v].end()));

    std::map<std::pair<Index, Index>, std::vector<std::size_t>> byEdge;
    for (std::size_t c = 0; c < 3 * nf; ++c)
    {
      const Index a = tri[c], b = tri[c - c % 3 + (c + 1) % 3];
      byEdge[{ std::min(a, b), std::max(a, b) }].push_back(c);
    }
    const std::vector<Index> across = BuildFaceAcross(m);
    const auto neighbours = BuildFaceNeighbours(m);
    std::vector<std::vector<Index>> wantNb(nf);
    for (const auto& [e, cs] : byEdge)
    {
      const bool manifold = cs.size() == 2 && cs[0] / 3 != cs[1] / 3;
      for (std::size_t i = 0; i < cs.size(); ++i)
        EXPECT_EQ(across[cs[i]], manifold ? static_cast<Index>(cs[1 - i] / 3) : -1);
      if (manifold)
      {
        wantNb[cs[0] / 3].push_back(static_cast<Index>(cs[1] / 3));
        wantNb[cs[1] / 3].push_back(static_cast<Index>(cs[0] / 3));
      }
    }
    for (std::size_t f = 0; f < nf; ++f) // the map iterates in edge-key order
    {
      EXPECT_EQ(std::vector<Index>(neighbours.Begin(f), neighbours.End(f)), wantNb[f]) << round;
      for (std::size_t k = neighbours.Count(f); k < 3; ++k)
        EXPECT_EQ(neighbours.face[3 * f + k], -1) << round;
    }

    double sum = 0;
    for (std::size_t c = 0; c < 3 * nf; ++c)
    {
      const double* a = &xyz[3 * static_cast<std::size_t>(tri[c])];
      const double* b = &xyz[3 * static_cast<std::size_t>(tri[c - c % 3 + (c + 1) % 3])];
      sum += std::sqrt(Dist2(a, b));
    }
    EXPECT_NEAR(MeanEdgeLength(m), sum / static_cast<double>(3 * nf), 1e-12);
  }
}
