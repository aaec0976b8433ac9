// SPDX-License-Identifier: GPL-3.0-or-later
// The speed of surface-private (embed with its record; extract: record,
// registration, the samples' lines) on about 2k, 40k and 400k vertices
// (MESHMARK_BENCH_THREADS threads, default 1). The extraction reads a copy
// in another pose, so registration does its full work.
//   surface_private_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "bench_meshes.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkSurfacePrivateEmbed.h"
#include "vtkSurfacePrivateExtract.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

namespace
{
using namespace meshmark_bench;

const char* kMethod = "surface_private";

struct Loaded
{
  vtkSmartPointer<vtkPolyData> mesh, moved;
};

Loaded Make(int i)
{
  Loaded l;
  l.mesh = LoadMesh(i);
  l.moved = Moved(EmbedOnce<vtkSurfacePrivateEmbed>(l.mesh, RecordPath(kMethod, i)));
  return l;
}

Loaded& Get(int i)
{
  return Cached(i, Make);
}

void BM_SurfacePrivateEmbed(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  EmbedWithRecord<vtkSurfacePrivateEmbed>(state, Get(i).mesh, RecordPath(kMethod, i) + ".embed");
}

void BM_SurfacePrivateExtract(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  ExtractWithRecord<vtkSurfacePrivateExtract>(
    state, Get(i).mesh, Get(i).moved, RecordPath(kMethod, i));
}
} // namespace

BENCHMARK(BM_SurfacePrivateEmbed)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfacePrivateExtract)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv)
{
  vtkSMPTools::Initialize(BenchThreads());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  for (int i = 0; i < 3; ++i)
    std::remove(RecordPath(kMethod, i).c_str());
  return 0;
}
