// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark's attacks (filters/attacks) against their definitions.
#include "attacks/attack_geometry.h"
#include "polydata_access.h"
#include "test_support.h"
#include "vtkClusterAttack.h"
#include "vtkCropAttack.h"
#include "vtkNew.h"
#include "vtkQuantizeAttack.h"
#include "vtkRemeshAttack.h"
#include "vtkSimplifyAttack.h"
#include "vtkSmoothAttack.h"
#include "vtkSubdivideAttack.h"
#include "vtkSurfaceDistance.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace meshmark_test;

TEST(Attacks, SimplifyRemovesThePercentageOfFaces)
{
  auto mesh = LoadMesh(DataPath("armadillo.off"));
  for (int method : { 0, 1 })
    for (double r : { 30.0, 70.0 })
    {
      auto out = ApplyAttack<vtkSimplifyAttack>(mesh,
        [&](vtkSimplifyAttack* a)
        {
          a->SetPercent(r);
          a->SetMethod(method);
        });
      const double removed =
        100.0 * (1.0 - double(out->GetNumberOfPolys()) / double(mesh->GetNumberOfPolys()));
      EXPECT_NEAR(removed, r, 1.0) << "method " << method;
    }
}

TEST(Attacks, ClusteringRemovesAboutThePercentage)
{
  auto mesh = LoadMesh(DataPath("bunny00.off"));
  auto out = ApplyAttack<vtkClusterAttack>(mesh, [](vtkClusterAttack* a) { a->SetPercent(30); });
  const double removed =
    100.0 * (1.0 - double(out->GetNumberOfPolys()) / double(mesh->GetNumberOfPolys()));
  EXPECT_NEAR(removed, 30.0, 3.0);
}

TEST(Attacks, CropRemovesThePercentageOfVertices)
{
  auto mesh = LoadMesh(DataPath("bunny00.off"));
  for (double x : { 10.0, 30.0, 50.0 })
  {
    auto out = ApplyAttack<vtkCropAttack>(mesh,
      [&](vtkCropAttack* a)
      {
        a->SetPercent(x);
        a->SetSeed(2);
      });
    const double removed =
      100.0 * (1.0 - double(out->GetNumberOfPoints()) / double(mesh->GetNumberOfPoints()));
    // The plane removes exactly x %; a few more go when no face keeps them.
    EXPECT_GE(removed, x - 0.01);
    EXPECT_LE(removed, x + 0.5);
  }
}

TEST(Attacks, QuantizationSnapsToTheGrid)
{
  auto mesh = LoadMesh(DataPath("cow.off"));
  auto out = ApplyAttack<vtkQuantizeAttack>(mesh, [](vtkQuantizeAttack* a) { a->SetBits(7); });
  double b[6];
  mesh->GetBounds(b);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); i += 37)
  {
    double p[3];
    out->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
    {
      const double cells = (p[k] - b[2 * k]) / ((b[2 * k + 1] - b[2 * k]) / 128.0);
      EXPECT_NEAR(cells, std::round(cells), 1e-6);
    }
  }
}

TEST(Attacks, LaplacianSmoothingFollowsTheProtocolRule)
{
  // One iteration by hand on a vertex of the grid: p + 0.1 (mean - p).
  auto grid = FlatGrid(4, 0.0);
  meshmark::TriMesh m = TriMeshOf(grid);
  m.xyz[3 * 12 + 2] = 1.0; // lift the centre vertex
  std::vector<double> xyz = m.xyz;
  meshmark::LaplacianSmooth(xyz.data(), m.view(), 0.1, 1);
  // The centre vertex of a 4x4 grid has 6 edge neighbours, all at z = 0.
  EXPECT_NEAR(xyz[3 * 12 + 2], 1.0 + 0.1 * (0.0 - 1.0), 1e-12);
  auto pd = meshmark::PolyDataFromTriangles(m);
  auto out = ApplyAttack<vtkSmoothAttack>(pd, [](vtkSmoothAttack* a) { a->SetIterations(1); });
  double p[3];
  out->GetPoint(12, p);
  EXPECT_NEAR(p[2], 0.9, 1e-12);
}

TEST(Attacks, SubdivisionSchemes)
{
  auto mesh = LoadMesh(DataPath("cow.off"));
  const vtkIdType f = mesh->GetNumberOfPolys();
  for (int scheme : { 0, 1, 2 })
  {
    auto out =
      ApplyAttack<vtkSubdivideAttack>(mesh, [&](vtkSubdivideAttack* a) { a->SetScheme(scheme); });
    EXPECT_EQ(out->GetNumberOfPolys(), scheme == 2 ? 3 * f : 4 * f) << "scheme " << scheme;
  }
  // Midpoint subdivision does not change the surface (VTK writes its new
  // points in single precision: 1e-5 % of the diagonal is float rounding).
  auto mid = ApplyAttack<vtkSubdivideAttack>(mesh, [](vtkSubdivideAttack* a) { a->SetScheme(0); });
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(mesh);
  d->SetDistortedData(mid);
  d->SetNumberOfSamples(20000);
  d->Update();
  EXPECT_LT(d->GetHausdorff(), 1e-5);
}

TEST(Attacks, RemeshingHitsTheTargetEdgeLength)
{
  auto mesh = LoadMesh(DataPath("cow.off"));
  auto out = ApplyAttack<vtkRemeshAttack>(mesh, [](vtkRemeshAttack* a) { a->SetEdgeFactor(2.0); });
  // Twice the edge length: about a quarter of the faces.
  const double ratio = double(out->GetNumberOfPolys()) / double(mesh->GetNumberOfPolys());
  EXPECT_GT(ratio, 0.15);
  EXPECT_LT(ratio, 0.4);
}
