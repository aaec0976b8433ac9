// SPDX-License-Identifier: GPL-3.0-or-later
// The speed of the private methods with a record of their own: Benedens'
// normal bins (the embed filter, E1-E3 and the owner's record; the extract
// filter, record, registration and bins) and surface-private (embed with
// its record; extract: record, registration, the samples' lines), on about
// 2k, 40k and 400k vertices (MESHMARK_BENCH_THREADS threads, default 1).
// The extractions read a copy in another pose, so registration does its
// full work.
//   normal_bins_bench [--benchmark_filter=...]   (MESHMARK_DATA: fetched meshes)
#include "attacks/attack_similarity.h"
#include "bench_meshes.h"
#include "vtkNew.h"
#include "vtkNormalBinEmbed.h"
#include "vtkNormalBinExtract.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkSurfacePrivateEmbed.h"
#include "vtkSurfacePrivateExtract.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <unistd.h>

namespace
{
using meshmark_bench::kMeshes;

std::string RecordPath(int i)
{
  return "/tmp/meshmark-nb-bench-" + std::to_string(getpid()) + "-" + std::to_string(i) + ".json";
}

struct Loaded
{
  vtkSmartPointer<vtkPolyData> mesh, moved, surfaceMoved;
};

// A deep copy of data in another pose (a fixed similarity).
vtkSmartPointer<vtkPolyData> Moved(vtkPolyData* data)
{
  auto moved = vtkSmartPointer<vtkPolyData>::New();
  moved->DeepCopy(data);
  const meshmark::Similarity s = meshmark::DrawSimilarity(7, 1.0);
  for (vtkIdType p = 0; p < moved->GetNumberOfPoints(); ++p)
  {
    double x[3];
    moved->GetPoints()->GetPoint(p, x);
    meshmark::ApplySimilarity(x, 1, s);
    moved->GetPoints()->SetPoint(p, x);
  }
  return moved;
}

std::string SurfaceRecordPath(int i)
{
  return RecordPath(i) + ".surface";
}

Loaded Make(int i)
{
  Loaded l;
  l.mesh = meshmark_bench::LoadMesh(i);
  vtkNew<vtkNormalBinEmbed> e;
  e->SetKeyBytes("bench");
  e->SetPayloadHex("0123456789abcdef");
  e->SetRecordFile(RecordPath(i).c_str());
  e->SetInputData(l.mesh);
  e->Update();
  l.moved = Moved(e->GetOutput());
  vtkNew<vtkSurfacePrivateEmbed> sp;
  sp->SetKeyBytes("bench");
  sp->SetPayloadHex("0123456789abcdef");
  sp->SetRecordFile(SurfaceRecordPath(i).c_str());
  sp->SetInputData(l.mesh);
  sp->Update();
  l.surfaceMoved = Moved(sp->GetOutput());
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

// The embed filter Embed on mesh i, writing its record to a file of its
// own (the fixture's record stays for the extraction).
template<class Embed>
void EmbedWithRecord(benchmark::State& state, const std::string& record)
{
  const int i = static_cast<int>(state.range(0));
  vtkPolyData* mesh = Get(i).mesh;
  for (auto _ : state)
  {
    vtkNew<Embed> e;
    e->SetKeyBytes("bench");
    e->SetPayloadHex("0123456789abcdef");
    e->SetRecordFile(record.c_str());
    e->SetInputData(mesh);
    e->Update();
    benchmark::DoNotOptimize(e->GetOutput()->GetNumberOfPoints());
  }
  std::remove(record.c_str());
  Label(state, i);
}

// The extract filter Extract on the fixture's copy in another pose, which
// must read every bit.
template<class Extract>
void ExtractWithRecord(benchmark::State& state, vtkPolyData* moved, const std::string& record)
{
  for (auto _ : state)
  {
    vtkNew<Extract> x;
    x->SetKeyBytes("bench");
    x->SetRecordFile(record.c_str());
    x->SetExpectedPayloadHex("0123456789abcdef");
    x->SetInputData(moved);
    x->Update();
    if (x->GetBitErrorRate() != 0)
    {
      state.SkipWithError("extraction failed");
      break;
    }
  }
  Label(state, static_cast<int>(state.range(0)));
}

void BM_NormalBinEmbed(benchmark::State& state)
{
  EmbedWithRecord<vtkNormalBinEmbed>(
    state, RecordPath(static_cast<int>(state.range(0))) + ".embed");
}

void BM_NormalBinExtract(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  ExtractWithRecord<vtkNormalBinExtract>(state, Get(i).moved, RecordPath(i));
}

void BM_SurfacePrivateEmbed(benchmark::State& state)
{
  EmbedWithRecord<vtkSurfacePrivateEmbed>(
    state, SurfaceRecordPath(static_cast<int>(state.range(0))) + ".embed");
}

void BM_SurfacePrivateExtract(benchmark::State& state)
{
  const int i = static_cast<int>(state.range(0));
  ExtractWithRecord<vtkSurfacePrivateExtract>(state, Get(i).surfaceMoved, SurfaceRecordPath(i));
}
} // namespace

BENCHMARK(BM_NormalBinEmbed)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NormalBinExtract)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfacePrivateEmbed)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfacePrivateExtract)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv)
{
  vtkSMPTools::Initialize(meshmark_bench::BenchThreads());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  for (int i = 0; i < 3; ++i)
  {
    std::remove(RecordPath(i).c_str());
    std::remove(SurfaceRecordPath(i).c_str());
  }
  return 0;
}
