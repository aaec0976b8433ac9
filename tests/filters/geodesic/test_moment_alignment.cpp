// SPDX-License-Identifier: GPL-3.0-or-later
// Volume-moment alignment (vtkMomentAlignment, geometry/volume_moments.h):
// poses recovered, volumes and holes.
#include "attacks/attack_similarity.h"
#include "geometry/volume_moments.h"
#include "polydata_access.h"
#include "test_attack_helper.h"
#include "test_support.h"
#include "trial_support.h"
#include "vtkMassProperties.h"
#include "vtkNew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace meshmark;

namespace
{
// Angle (degrees) of the rotation taking frame a's axes to frame b's, after
// undoing the known rotation Q applied to the mesh of b.
double FrameAngleDegrees(const MomentFrame& a, const MomentFrame& b, const std::array<double, 9>& Q)
{
  // Expected: b.axes = a.axes Q^T, so E = b.axes Q a.axes^T = I.
  double M[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      double s = 0;
      for (int k = 0; k < 3; ++k)
      {
        double bq = 0;
        for (int l = 0; l < 3; ++l)
          bq += b.axes[static_cast<std::size_t>(i)][static_cast<std::size_t>(l)] *
                Q[static_cast<std::size_t>(3 * l + k)];
        s += bq * a.axes[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
      }
      M[i][j] = s;
    }
  const double c = std::clamp((M[0][0] + M[1][1] + M[2][2] - 1) / 2, -1.0, 1.0);
  return std::acos(c) * 180 / M_PI;
}

// "name:level" as the command line spells it.
using meshmark_test::Attack;
} // namespace

class MomentAlignment : public ::testing::TestWithParam<const char*>
{
};

TEST_P(MomentAlignment, RecoversThePoseOfTransformedAndAttackedCopies)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(GetParam()));
  TriMesh m;
  ASSERT_EQ(TrianglesFromPolyData(pd, m), "");
  const MomentFrame ref = ComputeMomentFrame(m.view());
  ASSERT_TRUE(ref.closed) << GetParam();
  std::printf("%s: skewness %.3f %.3f %.3f, eigenvalue ratios %.3f %.3f\n",
    GetParam(),
    ref.skewness[0],
    ref.skewness[1],
    ref.skewness[2],
    ref.eigenvalues[1] / ref.eigenvalues[0],
    ref.eigenvalues[2] / ref.eigenvalues[1]);
  for (const char* attack : { "none", "noise:0.1", "simplify:50" })
  {
    auto attacked = std::string(attack) == "none" ? pd : Attack(pd, attack);
    TriMesh a;
    ASSERT_EQ(TrianglesFromPolyData(attacked, a), "");
    for (std::uint64_t seed : { 1, 2, 3 })
    {
      const Similarity sim = DrawSimilarity(seed, 1.0);
      TriMesh t = a;
      ApplySimilarity(t.xyz.data(), t.num_vertices(), sim);
      const MomentFrame f = ComputeMomentFrame(t.view());
      const double angle = FrameAngleDegrees(ref, f, sim.rotation);
      std::printf("  %s, similarity %llu: axes within %.4f degrees\n",
        attack,
        static_cast<unsigned long long>(seed),
        angle);
      EXPECT_LT(angle, 0.5) << GetParam() << " " << attack << " seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ClosedRealMeshes,
  MomentAlignment,
  ::testing::Values("armadillo.off", "bunny00.off", "camel.off", "cow.off"),
  [](const auto& info)
  {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

TEST(MomentAlignment, ZerothMomentIsTheVolumeVtkMassPropertiesReports)
{
  for (const char* name : { "armadillo.off", "bunny00.off", "camel.off", "cow.off" })
  {
    auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(name));
    TriMesh m;
    ASSERT_EQ(TrianglesFromPolyData(pd, m), "");
    vtkNew<vtkMassProperties> mp;
    mp->SetInputData(pd);
    mp->Update();
    const MomentFrame f = ComputeMomentFrame(m.view());
    std::printf(
      "%s: volume %.9g (moments) vs %.9g (vtkMassProperties)\n", name, f.mass, mp->GetVolume());
    EXPECT_NEAR(f.mass, mp->GetVolume(), 1e-6 * mp->GetVolume()) << name;
    EXPECT_EQ(f.closing_faces, 0u) << name;
  }
}

TEST(MomentAlignment, OpenMeshHolesAreClosedForTheMoments)
{
  // Removing a few triangles from a closed mesh leaves the frame almost
  // unchanged: the cones over the holes stand in for the missing faces.
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("bunny00.off"));
  TriMesh m;
  ASSERT_EQ(TrianglesFromPolyData(pd, m), "");
  const MomentFrame full = ComputeMomentFrame(m.view());
  TriMesh holed = m;
  holed.tri.erase(holed.tri.begin() + 3 * 1000, holed.tri.begin() + 3 * 1003);
  const MomentFrame f = ComputeMomentFrame(holed.view());
  EXPECT_FALSE(f.closed);
  EXPECT_GT(f.closing_faces, 0u);
  const double angle = FrameAngleDegrees(full, f, { 1, 0, 0, 0, 1, 0, 0, 0, 1 });
  std::printf("bunny00 with 3 faces removed: %zu closing triangles, axes within %.5f degrees, "
              "volume %.6g vs %.6g\n",
    f.closing_faces,
    angle,
    f.mass,
    full.mass);
  EXPECT_LT(angle, 0.05);
  EXPECT_NEAR(f.mass, full.mass, 1e-3 * full.mass);
}
