// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmarks' meshes: about 2k, 40k and 400k vertices, read from the
// fetched-mesh folder (MESHMARK_DATA) and sanitized as every pipeline does.
#pragma once

#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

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
} // namespace meshmark_bench
