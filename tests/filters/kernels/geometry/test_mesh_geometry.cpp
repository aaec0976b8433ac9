// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh geometry (geometry/mesh_geometry.h): centroids, areas, scale.
#include "geometry/mesh_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

using namespace meshmark;

TEST(Geometry, CentroidsAreasAndScale)
{
  // Unit right triangle pair (square) in z = 0.
  std::vector<double> xyz = { 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0 };
  std::vector<Index> tri = { 0, 1, 2, 0, 2, 3 };
  const TriMeshView m{ xyz.data(), 4, tri.data(), 2 };
  const Vec3 c = SurfaceCentroid(m);
  EXPECT_NEAR(c[0], 1.0, 1e-12);
  EXPECT_NEAR(c[1], 1.0, 1e-12);
  const auto a = VertexAreas(m);
  EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0), 4.0, 1e-12);
  EXPECT_NEAR(BoundingBoxDiagonal(xyz.data(), 4), std::sqrt(8.0), 1e-12);
  EXPECT_NEAR(MeanDistanceToCentroid(xyz.data(), 4), std::sqrt(2.0), 1e-12);
}
