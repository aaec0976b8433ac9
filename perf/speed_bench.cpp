// SPDX-License-Identifier: GPL-3.0-or-later
// Read, sanitize and write times on small, medium and large real meshes:
// the reference every method's embedding and extraction is measured
// against (filters/<method>/<method>_bench.cpp), reading the mesh back
// from the .vtp that meshmark writes by default (VTK XML, appended raw
// binary, zlib-compressed).
//   speed_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "bench_meshes.h"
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
  vtkSmartPointer<vtkPolyData> read; // as read, not sanitized
  vtkSmartPointer<vtkPolyData> mesh; // sanitized
  std::string vtp;                   // the mesh as meshmark writes it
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
  vtkPolyData* mesh = Get(i).mesh;
  const std::string file = Get(i).vtp + ".out.vtp";
  for (auto _ : state)
    vtkMeshMarkWriter::WritePolyData(mesh, file);
  std::remove(file.c_str());
  Label(state, i);
}

} // namespace

BENCHMARK(BM_ReadVtp)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadFetched)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sanitize)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteVtp)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv)
{
  return meshmark_bench::Main(argc,
    argv,
    []
    {
      for (int i = 0; i < 3; ++i)
        std::remove(Get(i).vtp.c_str());
    });
}
