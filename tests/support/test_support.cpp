// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_support.h"

#include "polydata_access.h"

#include "normal_bins.h"

#include "crypto/keyed_prf.h"
#include "crypto/payload_codec.h"
#include "geometry/mesh_geometry.h"
#include "vtkCellArray.h"
#include "vtkChoEmbed.h"
#include "vtkChoExtract.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPoints.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>

namespace meshmark_test
{
std::string DataPath(const std::string& name)
{
  const char* dir = std::getenv("MESHMARK_DATA");
  if (!dir)
  {
    ADD_FAILURE() << "MESHMARK_DATA is not set: run the tests through ctest (it fetches the data)";
    return name;
  }
  return std::string(dir) + "/" + name;
}

std::string SourceDataPath(const std::string& relative)
{
  const char* dir = std::getenv("MESHMARK_SOURCE_DATA");
  return std::string(dir ? dir : "data") + "/" + relative;
}

vtkSmartPointer<vtkPolyData> LoadMesh(const std::string& path)
{
  vtkNew<vtkMeshMarkReader> reader;
  reader->SetFileName(path.c_str());
  vtkNew<vtkMeshSanitize> clean;
  clean->SetInputConnection(reader->GetOutputPort());
  vtkNew<vtkMeshMarkErrorObserver> obs;
  obs->Watch(reader);
  obs->Watch(clean);
  clean->Update();
  EXPECT_FALSE(obs->HasError()) << path << ": " << (obs->HasError() ? obs->GetErrors()[0] : "");
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(clean->GetOutput());
  return out;
}

vtkSmartPointer<vtkPolyData> MakeBumpySphere(int levels)
{
  const meshmark::TriMesh sphere = meshmark::UnitIcosphere(levels);
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (std::size_t i = 0; i < sphere.num_vertices(); ++i)
  {
    const double* p = &sphere.xyz[3 * i];
    // Smooth bumps: radius varies with direction.
    const double r =
      1.0 + 0.15 * std::sin(3 * p[0]) * std::cos(4 * p[1]) + 0.1 * std::sin(5 * p[2]);
    pts->InsertNextPoint(r * p[0], 0.8 * r * p[1], 1.2 * r * p[2]);
  }
  vtkNew<vtkCellArray> cells;
  for (std::size_t f = 0; f < sphere.num_faces(); ++f)
  {
    const vtkIdType tri[3] = { sphere.tri[3 * f], sphere.tri[3 * f + 1], sphere.tri[3 * f + 2] };
    cells->InsertNextCell(3, tri);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(pts);
  pd->SetPolys(cells);
  return pd;
}

vtkSmartPointer<vtkPolyData> Embed(vtkPolyData* mesh,
  const MarkSettings& s,
  const std::string& payload)
{
  vtkNew<vtkChoEmbed> e;
  e->SetVariant(s.method == "cho-mean" ? vtkChoEmbed::MEAN : vtkChoEmbed::VARIANCE);
  e->SetKeyBytes(s.key);
  e->SetPayloadHex(payload.c_str());
  e->SetNumberOfBits(s.bits);
  e->SetStrength(s.strength);
  e->SetAreaWeighted(s.area_weighted);
  e->SetErrorCorrection(s.ecc);
  e->SetInputData(mesh);
  vtkNew<vtkMeshMarkErrorObserver> obs;
  obs->Watch(e);
  e->Update();
  EXPECT_FALSE(obs->HasError()) << (obs->HasError() ? obs->GetErrors()[0] : "");
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(e->GetOutput());
  return out;
}

Extraction Extract(vtkPolyData* mesh, const MarkSettings& s)
{
  vtkNew<vtkChoExtract> x;
  x->SetVariant(s.method == "cho-mean" ? 0 : 1);
  x->SetKeyBytes(s.key);
  x->SetNumberOfBits(s.bits);
  x->SetStrength(s.strength);
  x->SetAreaWeighted(s.area_weighted);
  x->SetErrorCorrection(s.ecc);
  x->SetInputData(mesh);
  vtkNew<vtkMeshMarkErrorObserver> obs;
  obs->Watch(x);
  x->Update();
  EXPECT_FALSE(obs->HasError()) << (obs->HasError() ? obs->GetErrors()[0] : "");
  return { x->GetBitsString(), x->GetPayloadHex(), x->GetDecodedOk() };
}

double Ber(const std::string& a, const std::string& b)
{
  EXPECT_EQ(a.size(), b.size());
  if (a.size() != b.size() || a.empty())
    return 1.0;
  std::size_t d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d += a[i] != b[i];
  return static_cast<double>(d) / static_cast<double>(a.size());
}

std::string HexToBitString(const std::string& hex, int bits)
{
  return meshmark::BitsToString(meshmark::ParseHexBits(hex, static_cast<std::size_t>(bits)));
}

std::string RandomPayload(std::uint64_t seed, int bits)
{
  meshmark::Bits b = meshmark::KeyedStream(meshmark::SeedKey(seed), "test-payload")
                       .Bits(static_cast<std::size_t>(bits));
  return meshmark::BitsToHex(b);
}

double RmsVertexDisplacementPercent(vtkPolyData* a, vtkPolyData* b)
{
  const vtkIdType n = a->GetNumberOfPoints();
  std::vector<double> xyz(3 * static_cast<std::size_t>(n));
  double s = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    std::copy(p, p + 3, &xyz[3 * static_cast<std::size_t>(i)]);
    s +=
      (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
  }
  return 100.0 * std::sqrt(s / static_cast<double>(n)) /
         meshmark::BoundingBoxDiagonal(xyz.data(), static_cast<std::size_t>(n));
}
meshmark::TriMesh TriMeshOf(vtkPolyData* pd)
{
  meshmark::TriMesh m;
  EXPECT_EQ(meshmark::TrianglesFromPolyData(pd, m), "");
  return m;
}

vtkSmartPointer<vtkPolyData> FlatGrid(int n, double z0)
{
  meshmark::TriMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.xyz.insert(m.xyz.end(), { double(i) / n, double(j) / n, z0 });
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
    {
      const meshmark::Index a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.tri.insert(m.tri.end(), { a, b, d, a, d, c });
    }
  return meshmark::PolyDataFromTriangles(m);
}
} // namespace meshmark_test
