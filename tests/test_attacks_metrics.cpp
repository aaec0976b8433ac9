// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark's attacks against their definitions, and the Metro-style
// distances against analytic cases and CGAL's independent computation.
#include "test_meshes.h"
#include "test_support.h"

#include "MeshMarkPolyDataAccess.h"
#include "attacks/attack_geometry.h"
#include "cgal/cgal_mesh_ops.h"
#include "geometry/mesh_geometry.h"
#include "geometry/surface_sampling.h"
#include "vtkClusterAttack.h"
#include "vtkCropAttack.h"
#include "vtkMSDM2.h"
#include "vtkNew.h"
#include "vtkNoiseAttack.h"
#include "vtkQuantizeAttack.h"
#include "vtkRemeshAttack.h"
#include "vtkSimilarityAttack.h"
#include "vtkSimplifyAttack.h"
#include "vtkSmoothAttack.h"
#include "vtkSubdivideAttack.h"
#include "vtkSurfaceDistance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace meshmark_test;

namespace
{
template<typename A, typename Setup>
vtkSmartPointer<vtkPolyData> ApplyAttack(vtkPolyData* in, Setup setup)
{
  vtkNew<A> a;
  setup(a.Get());
  a->SetInputData(in);
  a->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(a->GetOutput());
  return out;
}

meshmark::TriMesh Tri(vtkPolyData* pd)
{
  meshmark::TriMesh m;
  EXPECT_EQ(meshmark::TrianglesFromPolyData(pd, m), "");
  return m;
}

// A flat n x n grid of unit size in z = z0.
vtkSmartPointer<vtkPolyData> Grid(int n, double z0)
{
  meshmark::TriMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.xyz.insert(m.xyz.end(), { double(i) / n, double(j) / n, z0 });
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
    {
      const meshmark::Index a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.tri.insert(m.tri.end(), { a, b, d, a, d, c });
    }
  return meshmark::PolyDataFromTriangles(m);
}
} // namespace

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
  auto grid = Grid(4, 0.0);
  meshmark::TriMesh m = Tri(grid);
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

TEST(Metrics, ParallelPlanesAtKnownDistance)
{
  auto a = Grid(10, 0.0), b = Grid(7, 0.01);
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(a);
  d->SetDistortedData(b);
  d->SetNumberOfSamples(5000);
  d->Update();
  const double pct = 100.0 * 0.01 / d->GetDiagonal();
  EXPECT_NEAR(d->GetMRMS(), pct, 1e-9);
  EXPECT_NEAR(d->GetHausdorff(), pct, 1e-9);
}

TEST(Metrics, ZeroForIdenticalMeshesAndGrowsWithNoise)
{
  auto mesh = LoadMesh(DataPath("armadillo.off"));
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(mesh);
  d->SetDistortedData(mesh);
  d->SetNumberOfSamples(20000);
  d->Update();
  EXPECT_LT(d->GetMRMS(), 1e-10);
  double last = 0;
  for (double a : { 0.05, 0.1, 0.3 })
  {
    auto noisy = ApplyAttack<vtkNoiseAttack>(mesh, [&](vtkNoiseAttack* n) { n->SetAmplitude(a); });
    d->SetDistortedData(noisy);
    d->Update();
    EXPECT_GT(d->GetMRMS(), last);
    last = d->GetMRMS();
  }
}

TEST(Metrics, HausdorffAgreesWithCgalWithinFivePercent)
{
  auto mesh = LoadMesh(DataPath("armadillo.off"));
  for (int iterations : { 10, 30 })
  {
    auto smooth =
      ApplyAttack<vtkSmoothAttack>(mesh, [&](vtkSmoothAttack* a) { a->SetIterations(iterations); });
    vtkNew<vtkSurfaceDistance> d;
    d->SetReferenceData(mesh);
    d->SetDistortedData(smooth);
    d->SetNumberOfSamples(400000);
    d->Update();
    const meshmark::TriMesh a = Tri(mesh), b = Tri(smooth);
    const double area = meshmark::SurfaceArea(a.view());
    const double cgal = meshmark::CgalApproximateHausdorff(a.view(), b.view(), 400000.0 / area);
    const double ours = d->GetMaxReferenceToDistorted() * d->GetDiagonal() / 100.0;
    std::cout << "smoothing " << iterations << ": one-sided Hausdorff ours " << ours << ", CGAL "
              << cgal << " (model units); MRMS " << d->GetMRMS() << " %\n";
    EXPECT_NEAR(ours, cgal, 0.05 * cgal);
  }
}

TEST(Metrics, SameSimilarityOnBothMeshesKeepsThePercentages)
{
  auto mesh = LoadMesh(DataPath("cow.off"));
  auto noisy = ApplyAttack<vtkNoiseAttack>(mesh, [](vtkNoiseAttack* n) { n->SetAmplitude(0.2); });
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(mesh);
  d->SetDistortedData(noisy);
  d->SetNumberOfSamples(50000);
  d->Update();
  const double before = d->GetMRMS();
  // Scale both by 7 and shift: percentages of the diagonal stay.
  auto scaled = [](vtkPolyData* in)
  {
    meshmark::TriMesh m = Tri(in);
    for (std::size_t i = 0; i < m.xyz.size(); ++i)
      m.xyz[i] = 7.0 * m.xyz[i] + (i % 3 == 0 ? 3.0 : -1.0);
    return meshmark::PolyDataFromTriangles(m);
  };
  d->SetReferenceData(scaled(mesh));
  d->SetDistortedData(scaled(noisy));
  d->Update();
  EXPECT_NEAR(d->GetMRMS(), before, 1e-6 * before);
}

TEST(Msdm2, ZeroForIdenticalGrowsWithNoiseInvariantToSimilarity)
{
  // elephant.off has no coincident vertices: a seam would make the
  // closest-point matching ambiguous for moved copies.
  auto mesh = LoadMesh(DataPath("elephant.off"));
  vtkNew<vtkMSDM2> m;
  m->SetReferenceData(mesh);
  m->SetDistortedData(mesh);
  m->Update();
  EXPECT_LT(m->GetMSDM2(), 1e-9);
  double last = 0;
  std::vector<vtkSmartPointer<vtkPolyData>> noisy;
  for (double a : { 0.05, 0.2, 0.5 })
  {
    noisy.push_back(
      ApplyAttack<vtkNoiseAttack>(mesh, [&](vtkNoiseAttack* n) { n->SetAmplitude(a); }));
    m->SetDistortedData(noisy.back());
    m->Update();
    std::cout << "elephant, noise " << a << " %: MSDM2 " << m->GetMSDM2() << "\n";
    EXPECT_GT(m->GetMSDM2(), last);
    EXPECT_LT(m->GetMSDM2(), 1.0);
    last = m->GetMSDM2();
  }
  // The same similarity (rotation, scale, shift) applied to both meshes.
  const double before = [&]
  {
    m->SetDistortedData(noisy[1]);
    m->Update();
    return m->GetMSDM2();
  }();
  auto transformed = [](vtkPolyData* in)
  {
    vtkNew<vtkSimilarityAttack> s;
    s->SetSeed(9);
    s->SetInputData(in);
    s->Update();
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->DeepCopy(s->GetOutput());
    return out;
  };
  // The attack draws its translation from each mesh's own scale: use the
  // transform of the reference for both by applying it to the pair at once.
  meshmark::TriMesh r = Tri(mesh), d = Tri(noisy[1]);
  meshmark::TriMesh both = r;
  both.xyz.insert(both.xyz.end(), d.xyz.begin(), d.xyz.end());
  auto moved = Tri(transformed(meshmark::PolyDataFromTriangles(both)));
  meshmark::TriMesh r2 = r, d2 = d;
  std::copy(moved.xyz.begin(), moved.xyz.begin() + static_cast<long>(r.xyz.size()), r2.xyz.begin());
  std::copy(moved.xyz.begin() + static_cast<long>(r.xyz.size()), moved.xyz.end(), d2.xyz.begin());
  m->SetReferenceData(meshmark::PolyDataFromTriangles(r2));
  m->SetDistortedData(meshmark::PolyDataFromTriangles(d2));
  m->Update();
  EXPECT_NEAR(m->GetMSDM2(), before, 1e-3 * before);
}

TEST(Msdm2, SplitSeamsAreMeasuredAsTheWeldedSurface)
{
  // elephant in two pieces that meet at a split seam (coincident copies of
  // the seam's vertices). Such a mesh is measured as the surface it shows:
  // a reordering of it measures 0, and a displacement that moves each copy
  // with its original measures what it measures on the unsplit mesh.
  auto mesh = LoadMesh(DataPath("elephant.off"));
  const meshmark::TriMesh whole = Tri(mesh);
  std::vector<meshmark::Index> copies;
  const meshmark::TriMesh split = SplitAtSeam(whole, &copies);
  ASSERT_GT(copies.size(), 20u);
  // The vertices in reverse order.
  meshmark::TriMesh reversed = split;
  const auto nv = static_cast<meshmark::Index>(split.num_vertices());
  for (meshmark::Index v = 0; v < nv; ++v)
    std::copy(&split.xyz[3 * static_cast<std::size_t>(v)],
      &split.xyz[3 * static_cast<std::size_t>(v)] + 3,
      &reversed.xyz[3 * static_cast<std::size_t>(nv - 1 - v)]);
  for (auto& i : reversed.tri)
    i = nv - 1 - i;
  auto msdm2 = [](const meshmark::TriMesh& r, const meshmark::TriMesh& d)
  {
    vtkNew<vtkMSDM2> m;
    m->SetReferenceData(meshmark::PolyDataFromTriangles(r));
    m->SetDistortedData(meshmark::PolyDataFromTriangles(d));
    m->Update();
    EXPECT_EQ(m->GetOutput()->GetNumberOfPoints(), static_cast<vtkIdType>(d.num_vertices()));
    return m->GetMSDM2();
  };
  EXPECT_LT(msdm2(split, reversed), 1e-9);

  const meshmark::TriMesh noisy =
    Tri(ApplyAttack<vtkNoiseAttack>(mesh, [&](vtkNoiseAttack* n) { n->SetAmplitude(0.2); }));
  meshmark::TriMesh noisySplit = split;
  std::copy(noisy.xyz.begin(), noisy.xyz.end(), noisySplit.xyz.begin());
  for (std::size_t c = 0; c < copies.size(); ++c)
    std::copy(&noisy.xyz[3 * static_cast<std::size_t>(copies[c])],
      &noisy.xyz[3 * static_cast<std::size_t>(copies[c])] + 3,
      &noisySplit.xyz[3 * (whole.num_vertices() + c)]);
  const double unsplit = msdm2(whole, noisy);
  EXPECT_GT(unsplit, 0.05);
  EXPECT_NEAR(msdm2(split, noisySplit), unsplit, 1e-9 * unsplit);
}
