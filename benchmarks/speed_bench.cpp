// SPDX-License-Identifier: GPL-3.0-or-later
// Read, embed and extract times on small, medium and large real meshes.
// The reference is reading the mesh back from the .vtp that meshmark writes
// by default (VTK XML, appended raw binary, zlib-compressed).
//   speed_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "bench_meshes.h"
#include "vtkChoEmbed.h"
#include "vtkChoExtract.h"
#include "vtkMeshMarkOutputWindow.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshMarkWriter.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace
{
using meshmark_bench::kMeshes;

struct Loaded
{
  vtkSmartPointer<vtkPolyData> read;   // as read, not sanitized
  vtkSmartPointer<vtkPolyData> mesh;   // sanitized
  vtkSmartPointer<vtkPolyData> marked; // cho-mean watermarked
  std::string vtp;                     // the mesh as meshmark writes it
};

Loaded Make(int i)
{
  Loaded l;
  l.mesh = meshmark_bench::LoadMesh(i);
  {
    vtkNew<vtkMeshMarkReader> r;
    r->SetFileName(meshmark_bench::MeshPath(i).c_str());
    r->Update();
    l.read = vtkSmartPointer<vtkPolyData>::New();
    l.read->DeepCopy(r->GetOutput());
  }
  l.vtp = "/tmp/meshmark-bench-" + std::to_string(getpid()) + "-" + std::to_string(i) + ".vtp";
  vtkMeshMarkWriter::WritePolyData(l.mesh, l.vtp);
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

// Reading file with meshmark's reader, each iteration a fresh reader.
void ReadLoop(benchmark::State& state, const std::string& file)
{
  for (auto _ : state)
  {
    vtkNew<vtkMeshMarkReader> r;
    r->SetFileName(file.c_str());
    r->Update();
    benchmark::DoNotOptimize(r->GetOutput()->GetNumberOfPoints());
  }
}

// The .vtp that meshmark writes.
void BM_ReadVtp(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  ReadLoop(state, Get(i).vtp);
  Label(state, i);
}

// The fetched file itself (.js, .off, .ply.gz).
void BM_ReadFetched(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  const std::string file = meshmark_bench::MeshPath(i);
  Get(i); // the fixture first, outside the timing
  ReadLoop(state, file);
  Label(state, i);
}

void BM_Sanitize(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  vtkPolyData* read = Get(i).read;
  for (auto _ : state)
  {
    vtkNew<vtkMeshSanitize> s;
    s->SetInputData(read);
    s->Update();
    benchmark::DoNotOptimize(s->GetOutput()->GetNumberOfPoints());
  }
  Label(state, i);
}

void BM_WriteVtp(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  vtkPolyData* mesh = Get(i).marked;
  const std::string file = Get(i).vtp + ".out.vtp";
  for (auto _ : state)
    vtkMeshMarkWriter::WritePolyData(mesh, file);
  std::remove(file.c_str());
  Label(state, i);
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

BENCHMARK(BM_ReadVtp)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadFetched)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sanitize)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteVtp)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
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
  vtkMeshMarkOutputWindow::Install();
  vtkSMPTools::Initialize(meshmark_bench::BenchThreads());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (int i = 0; i < 3; ++i)
    std::remove(Get(i).vtp.c_str());
  return 0;
}
