// SPDX-License-Identifier: GPL-3.0-or-later
// The geodesic method's speed: our fast marching against CGAL's heat method
// for one source (precomputation included), and the geodesic embed and
// extract filters, on about 2k, 40k and 400k vertices, one thread.
//   geodesic_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "MeshMarkPolyDataAccess.h"
#include "bench_meshes.h"
#include "cgal_geodesics.h"
#include "fast_marching.h"
#include "vtkGeodesicEmbed.h"
#include "vtkGeodesicExtract.h"
#include "vtkMeshMarkOutputWindow.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace
{
using meshmark_bench::kMeshes;

struct Loaded
{
  vtkSmartPointer<vtkPolyData> mesh;
  meshmark::TriMesh tri;
  vtkSmartPointer<vtkPolyData> marked[2]; // geodesic-mean, geodesic-var
};

Loaded Make(int i)
{
  Loaded l;
  l.mesh = meshmark_bench::LoadMesh(i);
  if (!meshmark::TrianglesFromPolyData(l.mesh, l.tri).empty())
  {
    std::fprintf(stderr, "%s: not a triangle mesh\n", kMeshes[i]);
    std::exit(1);
  }
  for (int v = 0; v < 2; ++v)
  {
    vtkNew<vtkGeodesicEmbed> e;
    e->SetVariant(v);
    e->SetKeyBytes("bench");
    e->SetPayloadHex("0123456789abcdef");
    e->SetInputData(l.mesh);
    e->Update();
    l.marked[v] = vtkSmartPointer<vtkPolyData>::New();
    l.marked[v]->DeepCopy(e->GetOutput());
  }
  return l;
}

Loaded& Get(int i)
{
  return meshmark_bench::Cached(i, Make);
}

void Label(benchmark::State& state, int i)
{
  meshmark_bench::Label(state, i, Get(i).mesh);
}

meshmark::SurfacePoint VertexSource(const meshmark::TriMesh& m)
{
  meshmark::SurfacePoint s;
  s.face = 0;
  const meshmark::Index v = m.tri[0];
  for (int k = 0; k < 3; ++k)
    s.point[static_cast<std::size_t>(k)] = m.xyz[3 * v + k];
  return s;
}

void BM_FastMarching(benchmark::State& state, bool unfold)
{
  const int i = static_cast<int>(state.range(0));
  const meshmark::TriMesh& m = Get(i).tri;
  const auto src = VertexSource(m);
  for (auto _ : state)
  {
    meshmark::FastMarching fm(m.view(), unfold); // set-up included
    benchmark::DoNotOptimize(fm.Distances(src).data());
  }
  Label(state, i);
}

void BM_HeatMethod(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  const meshmark::TriMesh& m = Get(i).tri;
  for (auto _ : state)
  {
    try
    {
      benchmark::DoNotOptimize(meshmark::CgalHeatGeodesicDistances(m.view(), m.tri[0]).data());
    }
    catch (const std::exception& e)
    {
      state.SkipWithError(e.what());
      break;
    }
  }
  Label(state, i);
}

void BM_GeodesicEmbed(benchmark::State& state, int variant)
{
  const int i = static_cast<int>(state.range(0));
  vtkPolyData* mesh = Get(i).mesh;
  for (auto _ : state)
  {
    vtkNew<vtkGeodesicEmbed> e;
    e->SetVariant(variant);
    e->SetKeyBytes("bench");
    e->SetPayloadHex("0123456789abcdef");
    e->SetInputData(mesh);
    e->Update();
    benchmark::DoNotOptimize(e->GetOutput()->GetNumberOfPoints());
  }
  Label(state, i);
}

void BM_GeodesicExtract(benchmark::State& state, int variant)
{
  const int i = static_cast<int>(state.range(0));
  vtkPolyData* mesh = Get(i).marked[variant];
  for (auto _ : state)
  {
    vtkNew<vtkGeodesicExtract> x;
    x->SetVariant(variant);
    x->SetKeyBytes("bench");
    x->SetInputData(mesh);
    x->Update();
    benchmark::DoNotOptimize(x->GetBitsString());
  }
  Label(state, i);
}
} // namespace

BENCHMARK_CAPTURE(BM_FastMarching, unfolding, true)
  ->DenseRange(0, 2)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FastMarching, direct, false)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HeatMethod)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GeodesicEmbed, mean, 0)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GeodesicEmbed, var, 1)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GeodesicExtract, mean, 0)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GeodesicExtract, var, 1)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv)
{
  vtkMeshMarkOutputWindow::Install();
  vtkSMPTools::Initialize(meshmark_bench::BenchThreads());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
