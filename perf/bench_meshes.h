// SPDX-License-Identifier: GPL-3.0-or-later
// What the speed benchmarks share (perf/ and each method folder's
// <method>_bench.cpp): the meshes, about 2k, 40k and 400k vertices, read
// from the fetched-mesh folder (MESHMARK_DATA) and sanitized as every
// pipeline does; fixtures, labels, and the private methods' embed and
// extract with a record.
#pragma once

#include "attacks/attack_similarity.h"
#include "vtkMeshMarkOutputWindow.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <unistd.h>

namespace meshmark_bench
{
constexpr const char* kMeshes[] = { "bunny.js", "bunny00.off", "dragon_vrip.ply.gz" };

/// The file of mesh i of kMeshes.
inline std::string MeshPath(int i)
{
  const char* dir = std::getenv("MESHMARK_DATA");
  return std::string(dir ? dir : "data/cache/meshes") + "/" + kMeshes[i];
}

/// Mesh i of kMeshes, sanitized; exits with a message when it is missing.
inline vtkSmartPointer<vtkPolyData> LoadMesh(int i)
{
  const std::string path = MeshPath(i);
  vtkNew<vtkMeshMarkReader> r;
  r->SetFileName(path.c_str());
  vtkNew<vtkMeshSanitize> s;
  s->SetInputConnection(r->GetOutputPort());
  s->Update();
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->DeepCopy(s->GetOutput());
  if (mesh->GetNumberOfPoints() == 0)
  {
    std::fprintf(stderr, "cannot read %s (run data/fetch.sh)\n", path.c_str());
    std::exit(1);
  }
  return mesh;
}

/// A benchmark's fixture for mesh i: made by make(i) on first use, then
/// kept for the run (one cache per fixture type).
template<class Fixture>
Fixture& Cached(int i, Fixture (*make)(int))
{
  static std::map<int, Fixture> cache;
  auto it = cache.find(i);
  if (it == cache.end())
    it = cache.emplace(i, make(i)).first;
  return it->second;
}

/// The benchmarks' thread count: MESHMARK_BENCH_THREADS, default 1 (the
/// targets are stated for one thread unless they say both).
inline int BenchThreads()
{
  const char* t = std::getenv("MESHMARK_BENCH_THREADS");
  const int n = t ? std::atoi(t) : 1;
  return n > 0 ? n : 1;
}

/// Labels a benchmark with mesh i's name and vertex count, also as the
/// "vertices" counter.
inline void Label(benchmark::State& state, int i, vtkPolyData* mesh)
{
  state.SetLabel(
    std::string(kMeshes[i]) + " " + std::to_string(mesh->GetNumberOfPoints()) + " vertices");
  state.counters["vertices"] = static_cast<double>(mesh->GetNumberOfPoints());
}

// The private methods' benchmarks (an embed filter writing the owner's
// record, an extract filter reading a copy with it).

/// A record file of this process for mesh i of a method.
inline std::string RecordPath(const std::string& method, int i)
{
  return "/tmp/meshmark-" + method + "-bench-" + std::to_string(getpid()) + "-" +
         std::to_string(i) + ".json";
}

/// A deep copy of data in another pose (a fixed similarity), so that an
/// extraction's registration does its full work.
inline vtkSmartPointer<vtkPolyData> Moved(vtkPolyData* data)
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

/// The embed filter Embed on mesh (mesh i), its record written to `record`.
template<class Embed>
vtkSmartPointer<vtkPolyData> EmbedOnce(vtkPolyData* mesh, const std::string& record)
{
  vtkNew<Embed> e;
  e->SetKeyBytes("bench");
  e->SetPayloadHex("0123456789abcdef");
  e->SetRecordFile(record.c_str());
  e->SetInputData(mesh);
  e->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(e->GetOutput());
  return out;
}

/// The benchmark of Embed on mesh i, writing its record to a file of its
/// own (the fixture's record stays for the extraction).
template<class Embed>
void EmbedWithRecord(benchmark::State& state, vtkPolyData* mesh, const std::string& record)
{
  for (auto _ : state)
    benchmark::DoNotOptimize(EmbedOnce<Embed>(mesh, record)->GetNumberOfPoints());
  std::remove(record.c_str());
  Label(state, static_cast<int>(state.range(0)), mesh);
}

/// The benchmark of Extract on the fixture's copy in another pose, which
/// must read every bit.
template<class Extract>
void ExtractWithRecord(benchmark::State& state,
  vtkPolyData* mesh,
  vtkPolyData* moved,
  const std::string& record)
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
  Label(state, static_cast<int>(state.range(0)), mesh);
}

/// A benchmark executable's main: VTK's messages through MeshMark's output
/// window, MESHMARK_BENCH_THREADS threads, the benchmarks asked for, then
/// cleanup (the fixtures' files).
inline int Main(int argc, char** argv, const std::function<void()>& cleanup = {})
{
  vtkMeshMarkOutputWindow::Install();
  vtkSMPTools::Initialize(BenchThreads());
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (cleanup)
    cleanup();
  return 0;
}

/// A private method's benchmarks, BM_<name>Embed and BM_<name>Extract on
/// each mesh: the embedding writing its record, the extraction reading the
/// fixture's copy in another pose with the fixture's record.
template<class Embed, class Extract>
int PrivateMethodMain(int argc, char** argv, const std::string& method, const std::string& name)
{
  struct Loaded
  {
    vtkSmartPointer<vtkPolyData> mesh, moved;
  };
  static std::string m;
  m = method;
  static auto make = [](int i)
  {
    Loaded l;
    l.mesh = LoadMesh(i);
    l.moved = Moved(EmbedOnce<Embed>(l.mesh, RecordPath(m, i)));
    return l;
  };
  static Loaded (*makeFn)(int) = [](int i) { return make(i); };
  benchmark::RegisterBenchmark(("BM_" + name + "Embed").c_str(),
    [](benchmark::State& state)
    {
      const int i = static_cast<int>(state.range(0));
      EmbedWithRecord<Embed>(state, Cached(i, makeFn).mesh, RecordPath(m, i) + ".embed");
    })
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("BM_" + name + "Extract").c_str(),
    [](benchmark::State& state)
    {
      const int i = static_cast<int>(state.range(0));
      const Loaded& l = Cached(i, makeFn);
      ExtractWithRecord<Extract>(state, l.mesh, l.moved, RecordPath(m, i));
    })
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond);
  return Main(argc,
    argv,
    []
    {
      for (int i = 0; i < 3; ++i)
        std::remove(RecordPath(m, i).c_str());
    });
}
} // namespace meshmark_bench
