// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the filter tests: real meshes from data/fetch.sh,
// synthetic shapes, and one-call embed/extract.
#pragma once

#include "mesh/mesh_types.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <cstdint>
#include <string>

namespace meshmark_test
{
/// Path of a fetched mesh (MESHMARK_DATA, set by CTest from data/fetch.sh).
std::string DataPath(const std::string& name);
/// Path of a mesh committed under data/ (MESHMARK_SOURCE_DATA).
std::string SourceDataPath(const std::string& relative);

/// Reads and sanitizes a mesh file; fails the test on error.
vtkSmartPointer<vtkPolyData> LoadMesh(const std::string& path);

/// A closed sphere of radius ~1 with smooth bumps (every vertex norm differs),
/// from an icosahedron subdivided `levels` times (10*4^levels + 2 vertices).
vtkSmartPointer<vtkPolyData> MakeBumpySphere(int levels);

struct MarkSettings
{
  std::string method = "cho-mean"; // cho-mean | cho-var
  std::string key = "test key";
  int bits = 64;
  double strength = 0.0; // method default
  bool area_weighted = false;
  bool ecc = false;
};

vtkSmartPointer<vtkPolyData> Embed(vtkPolyData* mesh,
  const MarkSettings& s,
  const std::string& payloadHex);

struct Extraction
{
  std::string bits;    // raw bits, '0'/'1'
  std::string payload; // hex
  bool decoded_ok = false;
};
Extraction Extract(vtkPolyData* mesh, const MarkSettings& s);

/// Fraction of differing characters of two equally long bit strings.
double Ber(const std::string& a, const std::string& b);
/// Hex payload as a bit string.
std::string HexToBitString(const std::string& hex, int bits);
/// A random hex payload of `bits` bits from a seed.
std::string RandomPayload(std::uint64_t seed, int bits);

/// The output of a filter of type A on `in` (deep-copied), after setup(a).
template<typename A, typename Setup>
vtkSmartPointer<vtkPolyData> ApplyAttack(vtkPolyData* in, Setup setup)
{
  vtkNew<A> a;
  setup(a.Get());
  a->SetInputData(in);
  a->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(a->GetOutput());
  return out;
}

/// The triangles of a polydata (fails the test if it has others).
meshmark::TriMesh TriMeshOf(vtkPolyData* pd);

/// A flat n x n grid of unit size in z = z0.
vtkSmartPointer<vtkPolyData> FlatGrid(int n, double z0);

/// RMS vertex displacement (percent of the bounding-box diagonal of a)
/// between two meshes with equal vertex order.
double RmsVertexDisplacementPercent(vtkPolyData* a, vtkPolyData* b);
} // namespace meshmark_test
