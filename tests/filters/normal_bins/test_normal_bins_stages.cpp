// SPDX-License-Identifier: GPL-3.0-or-later
// Benedens normal-bin method: consistent face orientation (E1).
#include "geometry/normal_orientation.h"
#include "normal_bins.h"

#include "attacks/attack_noise.h"
#include "crypto/keyed_prf.h"
#include "polydata_access.h"
#include "test_support.h"
#include "vtkNormalBinning.h"
#include "vtkNormalConsistency.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

using namespace meshmark;

namespace
{
TriMesh Load(const std::string& name)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(name));
  TriMesh m;
  EXPECT_EQ(TrianglesFromPolyData(pd, m), "");
  return m;
}

// A copy with a key-driven fraction of its faces reversed.
TriMesh FlipAtRandom(const TriMesh& m, double fraction, const std::string& seed)
{
  TriMesh out = m;
  KeyedStream rng(seed, "flip faces");
  for (std::size_t f = 0; f < out.num_faces(); ++f)
    if (rng.NextDouble() < fraction)
      std::swap(out.tri[3 * f + 1], out.tri[3 * f + 2]);
  return out;
}

std::size_t Disagreements(const std::vector<Index>& a, const std::vector<Index>& b)
{
  std::size_t n = 0;
  for (std::size_t f = 0; f < a.size() / 3; ++f)
    n += !SameOrientation(&a[3 * f], &b[3 * f]);
  return n;
}
} // namespace

class NormalConsistency : public ::testing::TestWithParam<const char*>
{
};

TEST_P(NormalConsistency, RandomlyFlippedFacesGetTheOriginalOrientationBack)
{
  const TriMesh m = Load(GetParam()); // closed and outward-oriented
  const TriMesh scrambled = FlipAtRandom(m, 0.3, GetParam());
  ASSERT_GT(Disagreements(scrambled.tri, m.tri), m.num_faces() / 5);
  const OrientationResult r = OrientByConnectivity(scrambled.view());
  EXPECT_EQ(Disagreements(r.tri, m.tri), 0u) << GetParam();
  EXPECT_EQ(r.components, 1u);
  // The centre-of-mass rule: how often it disagrees with the outward
  // orientation, and how many faces sit nearly tangent to its ray.
  const OrientationResult c = OrientFromCentre(scrambled.view());
  const std::size_t wrong = Disagreements(c.tri, m.tri);
  TriMesh noisy = m;
  AddNoise(noisy.xyz.data(), noisy.num_vertices(), 0.1, NoiseDistribution::Uniform, 5);
  const OrientationResult cn = OrientFromCentre(noisy.view());
  const std::size_t changed = Disagreements(cn.tri, OrientFromCentre(m.view()).tri);
  std::printf("%s (%zu faces): centre rule disagrees with the outward normal on %zu faces "
              "(%.1f %%); %zu faces within 5 degrees of tangent; noise 0.1 %% changes its "
              "choice on %zu faces\n",
    GetParam(),
    m.num_faces(),
    wrong,
    100.0 * static_cast<double>(wrong) / static_cast<double>(m.num_faces()),
    c.near_tangent,
    changed);
}

INSTANTIATE_TEST_SUITE_P(ClosedRealMeshes,
  NormalConsistency,
  ::testing::Values("armadillo.off", "bunny00.off", "cow.off"),
  [](const auto& info)
  {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

TEST(NormalConsistency, ConvexMeshGetsEveryNormalOutwardByBothRules)
{
  const TriMesh m = Load("ellipsoid.off");
  const TriMesh scrambled = FlipAtRandom(m, 0.5, "ellipsoid");
  double c[3] = { 0, 0, 0 };
  for (std::size_t i = 0; i < m.num_vertices(); ++i)
    for (int d = 0; d < 3; ++d)
      c[d] += m.xyz[3 * i + d] / static_cast<double>(m.num_vertices());
  for (const OrientationResult& r :
    { OrientByConnectivity(scrambled.view()), OrientFromCentre(scrambled.view()) })
  {
    std::size_t inward = 0;
    for (std::size_t f = 0; f < m.num_faces(); ++f)
    {
      const double* a = &m.xyz[3 * r.tri[3 * f]];
      const double* b = &m.xyz[3 * r.tri[3 * f + 1]];
      const double* p = &m.xyz[3 * r.tri[3 * f + 2]];
      const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double w[3] = { p[0] - a[0], p[1] - a[1], p[2] - a[2] };
      const double n[3] = {
        u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]
      };
      const double ray[3] = { a[0] - c[0], a[1] - c[1], a[2] - c[2] };
      inward += n[0] * ray[0] + n[1] * ray[1] + n[2] * ray[2] <= 0;
    }
    EXPECT_EQ(inward, 0u);
  }
}

TEST(NormalConsistency, FilterWritesUnitNormalsAndCounts)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  TriMesh m;
  ASSERT_EQ(TrianglesFromPolyData(pd, m), "");
  const TriMesh scrambled = FlipAtRandom(m, 0.2, "filter");
  vtkNew<vtkNormalConsistency> f;
  f->SetInputData(PolyDataFromTriangles(scrambled));
  f->Update();
  vtkDataArray* n = f->GetOutput()->GetCellData()->GetArray("Normals");
  ASSERT_NE(n, nullptr);
  ASSERT_EQ(n->GetNumberOfTuples(), static_cast<vtkIdType>(m.num_faces()));
  EXPECT_EQ(
    f->GetNumberOfFlippedFaces(), static_cast<vtkIdType>(Disagreements(scrambled.tri, m.tri)));
  TriMesh out;
  ASSERT_EQ(TrianglesFromPolyData(f->GetOutput(), out), "");
  EXPECT_EQ(Disagreements(out.tri, m.tri), 0u);
  for (vtkIdType i = 0; i < n->GetNumberOfTuples(); ++i)
  {
    double v[3];
    n->GetTuple(i, v);
    ASSERT_NEAR(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1.0, 1e-12);
  }
}

TEST(NormalBins, IcosahedronCountsAndSpacing)
{
  const std::size_t expected[] = { 12, 42, 162, 642 };
  for (int level = 0; level < 4; ++level)
  {
    const auto c = IcosahedronCentres(level);
    ASSERT_EQ(c.size(), expected[level]);
    for (const auto& d : c)
      ASSERT_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1.0, 1e-12);
    const auto r = BinRadii(c, 1.0);
    const double smallest = *std::min_element(r.begin(), r.end());
    const double largest = *std::max_element(r.begin(), r.end());
    std::printf("icosahedron level %d: %zu centres, half-spacing %.2f to %.2f degrees\n",
      level,
      c.size(),
      smallest * 180 / M_PI,
      largest * 180 / M_PI);
    EXPECT_GT(smallest, 0.7 * largest); // nearly uniform
  }
}

TEST(NormalBins, RadiiNeverLetBinsOverlap)
{
  for (const auto& c : { SpreadCentres(16),
         SpreadCentres(32),
         SpreadCentres(100),
         KeyCentres("bins", 50),
         IcosahedronCentres(1) })
  {
    const auto r = BinRadii(c, 22 * M_PI / 180);
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = i + 1; j < c.size(); ++j)
      {
        const double angle = std::acos(
          std::clamp(c[i][0] * c[j][0] + c[i][1] * c[j][1] + c[i][2] * c[j][2], -1.0, 1.0));
        ASSERT_LE(r[i] + r[j], angle + 1e-12);
      }
  }
  // 16 spread centres are far enough apart for the paper's 22 degrees.
  const auto r16 = BinRadii(SpreadCentres(16), 22 * M_PI / 180);
  EXPECT_NEAR(*std::min_element(r16.begin(), r16.end()), 22 * M_PI / 180, 1e-12);
}

TEST(NormalBins, AssignmentAndTheUnitCircleBorder)
{
  const auto c = SpreadCentres(32);
  const auto r = BinRadii(c, 10 * M_PI / 180);
  KeyedStream rng("directions", "test");
  std::vector<double> d;
  std::vector<Direction> dirs;
  for (int i = 0; i < 5000; ++i)
  {
    const auto u = rng.NextUnitVector();
    dirs.push_back(u);
    d.insert(d.end(), u.begin(), u.end());
  }
  const auto bin = AssignToBins(d, c, r);
  std::size_t inside = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i)
  {
    // Brute force: within radius of exactly the assigned centre.
    int hits = 0, which = -1;
    for (std::size_t b = 0; b < c.size(); ++b)
    {
      const double a = std::acos(
        std::clamp(dirs[i][0] * c[b][0] + dirs[i][1] * c[b][1] + dirs[i][2] * c[b][2], -1.0, 1.0));
      if (a <= r[b])
      {
        ++hits;
        which = static_cast<int>(b);
      }
    }
    ASSERT_LE(hits, 1);
    ASSERT_EQ(bin[i], which);
    if (which < 0)
      continue;
    ++inside;
    const auto& cb = c[static_cast<std::size_t>(which)];
    const auto p = BinMap2D(dirs[i], cb, MakeBinFrame(cb), r[static_cast<std::size_t>(which)]);
    ASSERT_LE(std::hypot(p[0], p[1]), 1.0 + 1e-9); // inside the unit circle
  }
  EXPECT_GT(inside, 0u);
  // A direction on the bin border maps onto the unit circle.
  const Direction centre = c[3];
  const BinFrame f = MakeBinFrame(centre);
  const double rr = r[3];
  const Direction onBorder = { std::cos(rr) * centre[0] + std::sin(rr) * f.u[0],
    std::cos(rr) * centre[1] + std::sin(rr) * f.u[1],
    std::cos(rr) * centre[2] + std::sin(rr) * f.u[2] };
  const auto q = BinMap2D(onBorder, centre, f, rr);
  EXPECT_NEAR(q[0], 1.0, 1e-9);
  EXPECT_NEAR(q[1], 0.0, 1e-9);
}

TEST(NormalBins, FilterBinsFacesAndDrawsTheOrientationHistogram)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("bunny00.off"));
  vtkNew<vtkNormalConsistency> orient;
  orient->SetInputData(pd);
  vtkNew<vtkNormalBinning> bins;
  bins->SetInputConnection(orient->GetOutputPort());
  bins->SetCentres(vtkNormalBinning::SPREAD);
  bins->SetNumberOfBins(16);
  bins->SetRadiusDegrees(22);
  bins->SetSelectedBins(8);
  bins->SetKeyText("owner");
  bins->Update();
  vtkPolyData* out = bins->GetOutput(0);
  vtkDataArray* id = out->GetCellData()->GetArray("BinId");
  ASSERT_NE(id, nullptr);
  TriMesh m;
  ASSERT_EQ(TrianglesFromPolyData(out, m), "");
  std::vector<double> area(16, 0.0);
  std::size_t binned = 0;
  for (vtkIdType f = 0; f < id->GetNumberOfTuples(); ++f)
  {
    const int b = static_cast<int>(id->GetComponent(f, 0));
    ASSERT_GE(b, -1);
    ASSERT_LT(b, 16);
    if (b < 0)
      continue;
    ++binned;
    const double* p = &m.xyz[3 * m.tri[3 * f]];
    const double* q = &m.xyz[3 * m.tri[3 * f + 1]];
    const double* r = &m.xyz[3 * m.tri[3 * f + 2]];
    const double u[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
    const double w[3] = { r[0] - p[0], r[1] - p[1], r[2] - p[2] };
    area[static_cast<std::size_t>(b)] += 0.5 * std::sqrt(std::pow(u[1] * w[2] - u[2] * w[1], 2) +
                                                         std::pow(u[2] * w[0] - u[0] * w[2], 2) +
                                                         std::pow(u[0] * w[1] - u[1] * w[0], 2));
  }
  EXPECT_GT(binned, m.num_faces() / 10);
  vtkPolyData* h = bins->GetOutput(1);
  ASSERT_EQ(h->GetNumberOfPoints(), 16);
  vtkDataArray* vec = h->GetPointData()->GetArray("BinArea");
  vtkDataArray* order = h->GetPointData()->GetArray("BinSelectedOrder");
  ASSERT_NE(vec, nullptr);
  ASSERT_NE(order, nullptr);
  std::vector<int> seen(8, 0);
  for (vtkIdType b = 0; b < 16; ++b)
  {
    double v[3];
    vec->GetTuple(b, v);
    EXPECT_NEAR(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]),
      area[static_cast<std::size_t>(b)],
      1e-9 * (1 + area[static_cast<std::size_t>(b)]));
    const int o = static_cast<int>(order->GetComponent(b, 0));
    if (o >= 0)
      ++seen[static_cast<std::size_t>(o)];
  }
  for (int s : seen)
    EXPECT_EQ(s, 1); // every bit has exactly one bin
  std::printf(
    "bunny00, 16 spread bins of 22 degrees: %zu of %zu faces binned\n", binned, m.num_faces());
}
