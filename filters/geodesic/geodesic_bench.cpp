// SPDX-License-Identifier: GPL-3.0-or-later
// The geodesic method's speed: our fast marching against CGAL's heat method
// for one source (precomputation included), and the geodesic embed and
// extract filters (geodesic-mean, -var, -robust, -private), on about 2k,
// 40k and 400k vertices, one thread. The extractions read an unattacked
// copy (geodesic-robust's source search spends its readings all the same:
// no step gains, so it halves the step until its budget of 16 is used).
//   geodesic_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "bench_meshes.h"
#include "cgal/cgal_geodesics.h"
#include "geometry/fast_marching.h"
#include "polydata_access.h"
#include "vtkGeodesicEmbed.h"
#include "vtkGeodesicExtract.h"
#include "vtkGeodesicPrivateEmbed.h"
#include "vtkGeodesicPrivateExtract.h"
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
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace
{
using meshmark_bench::kMeshes;

// geodesic-private's record files, removed at exit.
std::vector<std::string>& RecordFiles()
{
  static std::vector<std::string> files;
  return files;
}

struct Loaded
{
  vtkSmartPointer<vtkPolyData> mesh;
  meshmark::TriMesh tri;
  vtkSmartPointer<vtkPolyData> marked[3]; // geodesic-mean, -var, -robust
  vtkSmartPointer<vtkPolyData> privateMarked;
  std::string record; // geodesic-private's record file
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
  for (int v = 0; v < 3; ++v)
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
  char path[] = "/tmp/meshmark-bench-record-XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0)
  {
    std::perror("mkstemp");
    std::exit(1);
  }
  close(fd);
  l.record = path;
  vtkNew<vtkGeodesicPrivateEmbed> p;
  p->SetKeyBytes("bench");
  p->SetPayloadHex("0123456789abcdef");
  p->SetRecordFile(l.record.c_str());
  p->SetInputData(l.mesh);
  p->Update();
  l.privateMarked = vtkSmartPointer<vtkPolyData>::New();
  l.privateMarked->DeepCopy(p->GetOutput());
  RecordFiles().push_back(l.record);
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

void BM_GeodesicPrivateEmbed(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  vtkPolyData* mesh = Get(i).mesh;
  for (auto _ : state)
  {
    vtkNew<vtkGeodesicPrivateEmbed> e;
    e->SetKeyBytes("bench");
    e->SetPayloadHex("0123456789abcdef");
    e->RecordInMemoryOn(); // the record's size is what is measured
    e->SetInputData(mesh);
    e->Update();
    benchmark::DoNotOptimize(e->GetRecordText().size());
  }
  Label(state, i);
}

void BM_GeodesicPrivateExtract(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  const Loaded& l = Get(i);
  for (auto _ : state)
  {
    vtkNew<vtkGeodesicPrivateExtract> x;
    x->SetKeyBytes("bench");
    x->SetRecordFile(l.record.c_str());
    x->SetInputData(l.privateMarked);
    x->Update();
    benchmark::DoNotOptimize(x->GetBitsString());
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
BENCHMARK_CAPTURE(BM_GeodesicEmbed, robust, 2)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GeodesicExtract, robust, 2)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeodesicPrivateEmbed)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeodesicPrivateExtract)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv)
{
  return meshmark_bench::Main(argc,
    argv,
    []
    {
      for (const auto& f : RecordFiles())
        std::remove(f.c_str());
    });
}
