// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmarks' meshes: about 2k, 40k and 400k vertices, read from the
// fetched-mesh folder (MESHMARK_DATA) and sanitized as every pipeline does.
#pragma once

#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace meshmark_bench
{
constexpr const char* kMeshes[] = { "bunny.js", "bunny00.off", "dragon_vrip.ply.gz" };

/// Mesh i of kMeshes, sanitized; exits with a message when it is missing.
inline vtkSmartPointer<vtkPolyData> LoadMesh(int i)
{
  const char* dir = std::getenv("MESHMARK_DATA");
  const std::string path = std::string(dir ? dir : "data/cache/meshes") + "/" + kMeshes[i];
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
} // namespace meshmark_bench
