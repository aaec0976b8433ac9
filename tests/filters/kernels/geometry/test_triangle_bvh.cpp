// SPDX-License-Identifier: GPL-3.0-or-later
// The triangle BVH (geometry/triangle_bvh.h): closest points and line crossings against brute
// force.
#include "crypto/keyed_prf.h"
#include "formats/mesh_readers.h"
#include "geometry/mesh_geometry.h"
#include "geometry/triangle_bvh.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace meshmark;

TEST(TriangleBvh, ClosestPointOnTriangleRegions)
{
  const double a[3] = { 0, 0, 0 }, b[3] = { 1, 0, 0 }, c[3] = { 0, 1, 0 };
  double q[3], w[3];
  const double above[3] = { 0.25, 0.25, 2 };
  ClosestPointOnTriangle(above, a, b, c, q, w);
  EXPECT_DOUBLE_EQ(q[0], 0.25);
  EXPECT_DOUBLE_EQ(q[1], 0.25);
  EXPECT_DOUBLE_EQ(q[2], 0);
  EXPECT_NEAR(w[0], 0.5, 1e-15);
  const double beyondB[3] = { 3, -1, 1 };
  ClosestPointOnTriangle(beyondB, a, b, c, q, w);
  EXPECT_EQ(w[1], 1);
  const double nearHypotenuse[3] = { 1, 1, 0 };
  ClosestPointOnTriangle(nearHypotenuse, a, b, c, q, w);
  EXPECT_DOUBLE_EQ(q[0], 0.5);
  EXPECT_DOUBLE_EQ(q[1], 0.5);
  EXPECT_DOUBLE_EQ(w[1] + w[2], 1);
}

TEST(TriangleBvh, MatchesBruteForceAndBreaksTiesByLowestFace)
{
  // A random triangle soup with duplicated triangles (exact ties).
  KeyedStream rng("bvh test", "soup");
  TriMesh m;
  const int nt = 3000;
  for (int t = 0; t < nt; ++t)
  {
    const double cx = rng.NextDouble() * 10, cy = rng.NextDouble() * 10, cz = rng.NextDouble();
    for (int k = 0; k < 3; ++k)
    {
      m.xyz.push_back(cx + rng.NextDouble() - 0.5);
      m.xyz.push_back(cy + rng.NextDouble() - 0.5);
      m.xyz.push_back(cz + rng.NextDouble() - 0.5);
      m.tri.push_back(static_cast<Index>(m.tri.size()));
    }
  }
  for (int t = 0; t < 200; ++t) // copies of the first 200 faces, appended
    for (int k = 0; k < 3; ++k)
      m.tri.push_back(m.tri[static_cast<std::size_t>(3 * t + k)]);
  const TriangleBvh bvh(m.view());
  int ties = 0;
  for (int i = 0; i < 2000; ++i)
  {
    const double p[3] = {
      rng.NextDouble() * 12 - 1, rng.NextDouble() * 12 - 1, rng.NextDouble() * 4 - 2
    };
    double best = 1e300;
    Index bestFace = -1;
    int count = 0;
    for (std::size_t f = 0; f < m.num_faces(); ++f)
    {
      double q[3], w[3];
      const Index* t = &m.tri[3 * f];
      ClosestPointOnTriangle(p, &m.xyz[3 * t[0]], &m.xyz[3 * t[1]], &m.xyz[3 * t[2]], q, w);
      const double d = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                 (p[2] - q[2]) * (p[2] - q[2]));
      if (d < best)
      {
        best = d;
        bestFace = static_cast<Index>(f);
        count = 1;
      }
      else if (d == best)
        ++count;
    }
    const ClosestHit h = bvh.Closest(p);
    ASSERT_EQ(h.distance, best);
    ASSERT_EQ(h.face, bestFace);
    ties += count > 1;
  }
  EXPECT_GT(ties, 0); // some queries landed on a duplicated face
}

TEST(TriangleBvh, NearestOnLineIsTheBruteForceCrossingOfSmallestAbsT)
{
  // Two parallel squares, z = 0 and z = 1: from z = 0.4 upward the nearer
  // one is below (t = -0.4); with |t| <= 0.3 neither is met.
  const TriMesh two{ { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 },
    { 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7 } };
  const TriangleBvh b2(two.view());
  const double o[3] = { 0.3, 0.2, 0.4 }, up[3] = { 0, 0, 1 };
  LineHit h = b2.NearestOnLine(o, up, 10);
  EXPECT_EQ(h.face, 0);
  EXPECT_NEAR(h.t, -0.4, 1e-15);
  EXPECT_EQ(b2.NearestOnLine(o, up, 0.3).face, -1);
  const double o2[3] = { 0.3, 0.2, 0.7 };
  h = b2.NearestOnLine(o2, up, 10);
  EXPECT_GE(h.face, 2);
  EXPECT_NEAR(h.t, 0.3, 1e-15);
  const double side[3] = { 1, 0, 0 };
  EXPECT_EQ(b2.NearestOnLine(o, side, 10).face, -1); // parallel to both
  // Random lines through a bumpy ellipsoid against every face.
  const TriMesh m = meshmark_test::BumpyEllipsoid(3);
  const TriangleBvh bvh(m.view());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int met = 0;
  for (int k = 0; k < 200; ++k)
  {
    const double p[3] = { u(rng), u(rng), u(rng) }, d[3] = { u(rng), u(rng), u(rng) };
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < m.num_faces(); ++f)
    {
      // Brute force: the plane crossing, inside by barycentric signs.
      const double* a = &m.xyz[3 * m.tri[3 * f]];
      const double* b = &m.xyz[3 * m.tri[3 * f + 1]];
      const double* c = &m.xyz[3 * m.tri[3 * f + 2]];
      const Vec3 n = TriangleNormal(a, b, c);
      const double den = Dot(n.data(), d);
      if (den == 0)
        continue;
      const double ap[3] = { a[0] - p[0], a[1] - p[1], a[2] - p[2] };
      const double t = Dot(n.data(), ap) / den;
      const double x[3] = { p[0] + t * d[0], p[1] + t * d[1], p[2] + t * d[2] };
      const Vec3 n0 = TriangleNormal(x, b, c), n1 = TriangleNormal(a, x, c),
                 n2 = TriangleNormal(a, b, x);
      if (Dot(n0.data(), n.data()) >= 0 && Dot(n1.data(), n.data()) >= 0 &&
          Dot(n2.data(), n.data()) >= 0 && std::fabs(t) <= 0.8 && std::fabs(t) < std::fabs(best))
        best = t;
    }
    const LineHit hit = bvh.NearestOnLine(p, d, 0.8);
    if (std::isfinite(best))
    {
      ++met;
      ASSERT_GE(hit.face, 0) << k;
      EXPECT_NEAR(std::fabs(hit.t), std::fabs(best), 1e-9) << k;
    }
    else
      EXPECT_EQ(hit.face, -1) << k;
  }
  EXPECT_GT(met, 50);
}
