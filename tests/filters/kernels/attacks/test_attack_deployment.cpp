// SPDX-License-Identifier: GPL-3.0-or-later
// The deployment attacks' kernels (attacks/attack_deployment.h): Draco's
// round trip within its quantization step, meshoptimizer's simplifier at
// the triangle count asked for.
#include "attacks/attack_deployment.h"
#include "geometry/mesh_geometry.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

using namespace meshmark;

namespace
{
// The largest distance from a vertex of b to the nearest vertex of a
// (brute force: the meshes are small).
double MaxNearest(const TriMesh& a, const TriMesh& b)
{
  double worst = 0;
  for (std::size_t i = 0; i < b.num_vertices(); ++i)
  {
    double best = 1e300;
    for (std::size_t j = 0; j < a.num_vertices(); ++j)
    {
      double d = 0;
      for (int k = 0; k < 3; ++k)
        d += (a.xyz[3 * j + k] - b.xyz[3 * i + k]) * (a.xyz[3 * j + k] - b.xyz[3 * i + k]);
      best = std::min(best, d);
    }
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}
} // namespace

TEST(DracoAttack, RoundTripKeepsTheFacesAndMovesVerticesByAtMostTheQuantizationStep)
{
  const TriMesh m = meshmark_test::BumpyEllipsoid(3);
  const double diag = BoundingBoxDiagonal(m.xyz.data(), m.num_vertices());
  double previous = 1e300;
  for (int bits : { 8, 11, 14 })
  {
    const TriMesh d = DracoRoundTrip(m, bits);
    EXPECT_EQ(d.num_faces(), m.num_faces()) << bits;
    EXPECT_EQ(d.num_vertices(), m.num_vertices()) << bits;
    // Draco quantizes on a grid of 2^bits steps over the largest extent.
    const double step = diag / std::ldexp(1.0, bits);
    const double moved = MaxNearest(m, d);
    EXPECT_LE(moved, step) << bits;
    EXPECT_GT(moved, 0) << bits;
    EXPECT_LT(moved, previous) << "more bits move the vertices less";
    previous = moved;
  }
  EXPECT_THROW(DracoRoundTrip(m, 7), std::invalid_argument);
  EXPECT_THROW(DracoRoundTrip(m, 15), std::invalid_argument);
  EXPECT_THROW(DracoRoundTrip(TriMesh{}, 11), std::invalid_argument);
}

TEST(MeshoptSimplifyAttack, KeepsThePercentageOfTrianglesAndOnlyOriginalVertices)
{
  const TriMesh m = meshmark_test::BumpyEllipsoid(4); // 5,120 faces
  for (double keep : { 90.0, 50.0, 10.0 })
  {
    const TriMesh s = MeshoptSimplify(m, keep);
    const double want = m.num_faces() * keep / 100;
    EXPECT_NEAR(static_cast<double>(s.num_faces()), want, 0.02 * m.num_faces()) << keep;
    EXPECT_EQ(MaxNearest(m, s), 0.0) << "a vertex that is not one of the input's";
    std::vector<char> used(s.num_vertices(), 0);
    for (Index v : s.tri)
      used[static_cast<std::size_t>(v)] = 1;
    EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](char u) { return u != 0; }))
      << "an unreferenced vertex";
  }
  EXPECT_EQ(MeshoptSimplify(m, 100).num_faces(), m.num_faces());
  EXPECT_THROW(MeshoptSimplify(m, 0), std::invalid_argument);
  EXPECT_THROW(MeshoptSimplify(m, 101), std::invalid_argument);
}
