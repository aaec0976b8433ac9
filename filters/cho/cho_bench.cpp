// SPDX-License-Identifier: GPL-3.0-or-later
// The speed of Cho et al.'s methods (cho-mean, cho-var, area-weighted) on
// about 2k, 40k and 400k vertices (MESHMARK_BENCH_THREADS threads, default 1).
//   cho_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "bench_meshes.h"
#include "vtkChoEmbed.h"
#include "vtkChoExtract.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"

#include <benchmark/benchmark.h>

namespace
{
struct Loaded
{
  vtkSmartPointer<vtkPolyData> mesh;   // sanitized
  vtkSmartPointer<vtkPolyData> marked; // cho-mean watermarked
};

Loaded Make(int i)
{
  Loaded l;
  l.mesh = meshmark_bench::LoadMesh(i);
  vtkNew<vtkChoEmbed> e;
  e->SetKeyBytes("bench");
  e->SetPayloadHex("0123456789abcdef");
  e->SetInputData(l.mesh);
  e->Update();
  l.marked = vtkSmartPointer<vtkPolyData>::New();
  l.marked->DeepCopy(e->GetOutput());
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

void BM_Embed(benchmark::State& state, int variant, bool area)
{
  const int i = static_cast<int>(state.range(0));
  vtkPolyData* mesh = Get(i).mesh;
  for (auto _ : state)
  {
    vtkNew<vtkChoEmbed> e;
    e->SetVariant(variant);
    e->SetAreaWeighted(area);
    e->SetKeyBytes("bench");
    e->SetPayloadHex("0123456789abcdef");
    e->SetInputData(mesh);
    e->Update();
    benchmark::DoNotOptimize(e->GetOutput()->GetNumberOfPoints());
  }
  Label(state, i);
}

void BM_Extract(benchmark::State& state, int variant, bool area)
{
  const int i = static_cast<int>(state.range(0));
  vtkPolyData* mesh = Get(i).marked;
  for (auto _ : state)
  {
    vtkNew<vtkChoExtract> x;
    x->SetVariant(variant);
    x->SetAreaWeighted(area);
    x->SetKeyBytes("bench");
    x->SetInputData(mesh);
    x->Update();
    benchmark::DoNotOptimize(x->GetBitsString());
  }
  Label(state, i);
}
} // namespace

BENCHMARK_CAPTURE(BM_Embed, cho_mean, 0, false)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Embed, cho_var, 1, false)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Embed, cho_mean_area, 0, true)
  ->DenseRange(0, 2)
  ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Extract, cho_mean, 0, false)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Extract, cho_var, 1, false)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Extract, cho_mean_area, 0, true)
  ->DenseRange(0, 2)
  ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv)
{
  return meshmark_bench::Main(argc, argv);
}
