// SPDX-License-Identifier: GPL-3.0-or-later
// The Metro-style distances and MSDM2 (filters/metrics) against analytic cases
// and CGAL's independent computation.
#include "cgal/cgal_mesh_ops.h"
#include "geometry/surface_sampling.h"
#include "polydata_access.h"
#include "test_meshes.h"
#include "test_support.h"
#include "vtkMSDM2.h"
#include "vtkNew.h"
#include "vtkNoiseAttack.h"
#include "vtkSimilarityAttack.h"
#include "vtkSmoothAttack.h"
#include "vtkSurfaceDistance.h"

#include <gtest/gtest.h>

#include <iostream>

using namespace meshmark_test;

TEST(Metrics, ParallelPlanesAtKnownDistance)
{
  auto a = FlatGrid(10, 0.0), b = FlatGrid(7, 0.01);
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
    const meshmark::TriMesh a = TriMeshOf(mesh), b = TriMeshOf(smooth);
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
    meshmark::TriMesh m = TriMeshOf(in);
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
  meshmark::TriMesh r = TriMeshOf(mesh), d = TriMeshOf(noisy[1]);
  meshmark::TriMesh both = r;
  both.xyz.insert(both.xyz.end(), d.xyz.begin(), d.xyz.end());
  auto moved = TriMeshOf(transformed(meshmark::PolyDataFromTriangles(both)));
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
  const meshmark::TriMesh whole = TriMeshOf(mesh);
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
    TriMeshOf(ApplyAttack<vtkNoiseAttack>(mesh, [&](vtkNoiseAttack* n) { n->SetAmplitude(0.2); }));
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
