// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkWriter.h"

#include "polydata_access.h"

#include "formats/file_policy.h"
#include "formats/gltf.h"
#include "formats/mesh_formats.h"
#include "formats/text.h"
#include "formats/threemf.h"
#include "vtkMeshMarkErrorObserver.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPolyDataWriter.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLPolyDataWriter.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>

vtkStandardNewMacro(vtkMeshMarkWriter);

vtkMeshMarkWriter::vtkMeshMarkWriter() = default;

vtkMeshMarkWriter::~vtkMeshMarkWriter()
{
  this->SetFileName(nullptr);
  this->SetLikeFile(nullptr);
}

void vtkMeshMarkWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "LikeFile: " << (this->LikeFile ? this->LikeFile : "(none)") << "\n";
}

int vtkMeshMarkWriter::FillInputPortInformation(int, vtkInformation* info)
{
  meshmark::AcceptSurfaces(info);
  return 1;
}

const char* vtkMeshMarkWriter::SupportedExtensions()
{
  return ".vtp .vtk .ply .ply.gz .obj .stl .off .off.gz .gltf .glb .3mf .drc";
}

std::string vtkMeshMarkWriter::FormatOf(const std::string& name, bool* gzipped)
{
  std::string lower = name;
  std::transform(lower.begin(),
    lower.end(),
    lower.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  auto ends = [&](const std::string& e)
  { return lower.size() > e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0; };
  const bool gz = ends(".gz");
  if (gzipped)
    *gzipped = gz;
  if (gz)
    lower.resize(lower.size() - 3);
  for (const char* f : { "vtp", "vtk", "ply", "obj", "stl", "off", "gltf", "glb", "3mf", "drc" })
    if (ends(std::string(".") + f))
      return !gz || std::string(f) == "ply" || std::string(f) == "off" ? f : "";
  return "";
}

namespace
{
// The polygons and points as the kernels' formatters take them.
meshmark::PolygonMesh ToPolygonMesh(vtkPolyData* pd)
{
  meshmark::PolygonMesh m;
  m.xyz.resize(3 * static_cast<std::size_t>(pd->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
    pd->GetPoint(i, &m.xyz[3 * static_cast<std::size_t>(i)]);
  vtkCellArray* polys = pd->GetPolys();
  vtkIdType n;
  const vtkIdType* ids;
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    m.conn.insert(m.conn.end(), ids, ids + n);
    m.offsets.push_back(static_cast<meshmark::Index>(m.conn.size()));
  }
  return m;
}

// The point arrays a PLY or OBJ copy carries: normals, texture coordinates
// and 3- or 4-component unsigned-char colours (the reader's names).
meshmark::PointAttributes ToAttributes(vtkPolyData* pd)
{
  meshmark::PointAttributes a;
  const vtkIdType n = pd->GetNumberOfPoints();
  vtkPointData* p = pd->GetPointData();
  if (vtkDataArray* nr = p->GetNormals(); nr && nr->GetNumberOfComponents() == 3)
    for (vtkIdType i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        a.normals.push_back(static_cast<float>(nr->GetComponent(i, c)));
  if (vtkDataArray* t = p->GetTCoords(); t && t->GetNumberOfComponents() >= 2)
    for (vtkIdType i = 0; i < n; ++i)
      for (int c = 0; c < 2; ++c)
        a.uv.push_back(static_cast<float>(t->GetComponent(i, c)));
  auto* rgb = vtkUnsignedCharArray::SafeDownCast(p->GetScalars());
  if (rgb && (rgb->GetNumberOfComponents() == 3 || rgb->GetNumberOfComponents() == 4))
  {
    a.color_components = rgb->GetNumberOfComponents();
    a.colors.assign(rgb->GetPointer(0), rgb->GetPointer(0) + a.color_components * n);
  }
  return a;
}

// An array name as an XML attribute may hold it: valid UTF-8 (text.h) of
// characters XML allows is kept; every byte of anything else, a control
// character and " & < > ' become '_'. VTK 9.1's XML writer writes names
// as they are, so a name read from a hostile file (an OBJ material "a<b",
// a Latin-1 byte) made a .vtp no XML parser reads.
std::string XmlSafeName(const std::string& s)
{
  std::string out;
  for (std::size_t i = 0; i < s.size();)
  {
    const meshmark::Utf8Char u = meshmark::DecodeUtf8(s, i);
    const std::uint32_t cp = u.code_point;
    if (u.length == 0 || cp < 0x20 || cp == 0x7f || cp == 0xfffe || cp == 0xffff ||
        (cp < 0x80 && std::strchr("\"&<>'", static_cast<int>(cp))))
    {
      out.append(std::max<std::size_t>(u.length, 1), '_');
      i += std::max<std::size_t>(u.length, 1);
      continue;
    }
    out.append(s, i, u.length);
    i += u.length;
  }
  return out;
}

bool IsUnsafe(const char* n)
{
  return n && XmlSafeName(n) != n;
}

// An array's name or one of its component names (a VTP input's
// ComponentName0="a&quot;b" reads as a"b) is unsafe.
bool HasUnsafeName(vtkFieldData* fd)
{
  for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* a = fd->GetAbstractArray(i);
    if (IsUnsafe(a->GetName()))
      return true;
    if (a->HasAComponentName())
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
        if (IsUnsafe(a->GetComponentName(c)))
          return true;
  }
  return false;
}

// Renames the unsafe names of fd's arrays and of their components (fd
// belongs to a deep copy), keeping the array names distinct.
void MakeNamesSafe(vtkFieldData* fd)
{
  std::set<std::string> taken;
  for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
    if (const char* n = fd->GetAbstractArray(i)->GetName(); n && XmlSafeName(n) == n)
      taken.insert(n);
  for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* a = fd->GetAbstractArray(i);
    if (a->HasAComponentName())
      for (int c = 0; c < a->GetNumberOfComponents(); ++c)
        if (IsUnsafe(a->GetComponentName(c)))
          a->SetComponentName(c, XmlSafeName(a->GetComponentName(c)).c_str());
    if (!IsUnsafe(a->GetName()))
      continue;
    const std::string base = XmlSafeName(a->GetName());
    std::string name = base;
    for (int k = 2; taken.count(name); ++k)
      name = base + "_" + std::to_string(k);
    taken.insert(name);
    a->SetName(name.c_str());
  }
}

// VTP and legacy VTK through VTK's writers, into memory.
std::string VtkBytes(vtkPolyData* input, const std::string& fmt, std::string& err)
{
  vtkPolyData* pd = input;
  vtkNew<vtkPolyData> renamed;
  if (HasUnsafeName(input->GetPointData()) || HasUnsafeName(input->GetCellData()) ||
      HasUnsafeName(input->GetFieldData()))
  {
    renamed->DeepCopy(input); // the input's arrays keep their names
    MakeNamesSafe(renamed->GetPointData());
    MakeNamesSafe(renamed->GetCellData());
    MakeNamesSafe(renamed->GetFieldData());
    pd = renamed;
  }
  vtkNew<vtkMeshMarkErrorObserver> obs;
  std::string bytes;
  if (fmt == "vtp")
  {
    vtkNew<vtkXMLPolyDataWriter> w;
    obs->Watch(w);
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    w->SetCompressorTypeToZLib();
    w->WriteToOutputStringOn();
    w->SetInputData(pd);
    if (!w->Write() && !obs->HasError())
      err = "the VTK writer failed";
    bytes = w->GetOutputString();
  }
  else
  {
    vtkNew<vtkPolyDataWriter> w;
    obs->Watch(w);
    w->SetFileTypeToBinary();
    w->WriteToOutputStringOn();
    w->SetInputData(pd);
    if (!w->Write() && !obs->HasError())
      err = "the VTK writer failed";
    bytes = w->GetOutputStdString();
  }
  if (obs->HasError())
    err = obs->GetErrors().front();
  return bytes;
}
} // namespace

namespace
{
// The mesh's points, 3 per point.
std::vector<double> Points(vtkPolyData* pd)
{
  std::vector<double> xyz(3 * static_cast<std::size_t>(pd->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
    pd->GetPoint(i, &xyz[3 * static_cast<std::size_t>(i)]);
  return xyz;
}

// The files of a copy of `like` (the PLY, OBJ, glTF or 3MF file the mesh was
// read from) with the mesh's points (and for a PLY its normals) in place of
// its vertices'; none when it does not apply (another format; for PLY and
// OBJ another vertex count or integer coordinates, and the mesh is written
// as such). A glTF or 3MF copy that cannot be made is an error: writing a
// bare mesh instead would drop the scene.
std::vector<meshmark::GltfOutput> PatchedLike(vtkPolyData* pd,
  const std::string& name,
  bool gz,
  const std::string& like)
{
  bool likeGz = false;
  const std::string fmt = vtkMeshMarkWriter::FormatOf(name, nullptr);
  if (like.empty() ||
      (fmt != "ply" && fmt != "obj" && fmt != "gltf" && fmt != "glb" && fmt != "3mf") ||
      vtkMeshMarkWriter::FormatOf(like, &likeGz) != fmt || likeGz != gz)
    return {};
  // The input policy: a regular file only (a link named .ply to a device
  // would otherwise be read to the size cap).
  meshmark::CheckInputFile(like, "", "the file the copy is like", false);
  std::string bytes = meshmark::ReadFileBytes(like);
  if (likeGz)
    bytes = meshmark::Gunzip(bytes, like);
  const std::vector<double> xyz = Points(pd);
  if (fmt == "gltf" || fmt == "glb")
    return meshmark::PatchGltf(bytes, like, name, xyz);
  if (fmt == "3mf")
    return { { name, meshmark::PatchThreeMf(bytes, like, xyz) } };
  std::vector<double> normals;
  if (vtkDataArray* n = pd->GetPointData()->GetNormals())
    if (n->GetNumberOfComponents() == 3 && n->GetNumberOfTuples() == pd->GetNumberOfPoints())
    {
      normals.resize(xyz.size());
      for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
        n->GetTuple(i, &normals[3 * static_cast<std::size_t>(i)]);
    }
  try
  {
    return { { name,
      fmt == "obj" ? meshmark::PatchObj(bytes, name, xyz)
                   : meshmark::PatchPly(bytes, name, xyz, normals) } };
  }
  catch (const std::invalid_argument&)
  {
    return {};
  }
}
} // namespace

std::string vtkMeshMarkWriter::WritePolyData(vtkPolyData* pd,
  const std::string& name,
  const std::string& like)
{
  bool gz = false;
  const std::string fmt = FormatOf(name, &gz);
  if (!pd || pd->GetNumberOfPoints() == 0)
    return name + ": nothing to write (the mesh is empty)";
  if (fmt.empty())
    return name + ": unknown output extension (accepted: " + SupportedExtensions() + ")";
  // A non-finite point is a failed computation, never an output.
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
  {
    double p[3];
    pd->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return name + ": not written: vertex " + std::to_string(i) +
             " has a non-finite coordinate (a failed computation)";
  }
  std::string err, bytes;
  try
  {
    const std::vector<meshmark::GltfOutput> patched = PatchedLike(pd, name, gz, like);
    if (!patched.empty())
    {
      for (const auto& f : patched)
        meshmark::WriteFileAtomically(f.path, gz ? meshmark::Gzip(f.bytes) : f.bytes);
      return "";
    }
    if (fmt == "vtp" || fmt == "vtk")
      bytes = VtkBytes(pd, fmt, err);
    else if (fmt == "ply")
      bytes = meshmark::FormatPly(ToPolygonMesh(pd), ToAttributes(pd));
    else if (fmt == "obj")
      bytes = meshmark::FormatObj(ToPolygonMesh(pd), ToAttributes(pd));
    else if (fmt == "stl")
      bytes = meshmark::FormatStl(ToPolygonMesh(pd));
    else if (fmt == "glb")
      bytes = meshmark::FormatGlb(ToPolygonMesh(pd));
    else if (fmt == "gltf")
      bytes = meshmark::FormatGltf(ToPolygonMesh(pd));
    else if (fmt == "3mf")
      bytes = meshmark::FormatThreeMf(ToPolygonMesh(pd));
    else if (fmt == "drc")
      bytes = meshmark::FormatDraco(ToPolygonMesh(pd));
    else
      bytes = meshmark::FormatOff(ToPolygonMesh(pd));
    if (err.empty())
      meshmark::WriteFileAtomically(name, gz ? meshmark::Gzip(bytes) : bytes);
  }
  catch (const meshmark::OutputError& e)
  {
    return e.what();
  }
  catch (const std::exception& e)
  {
    err = e.what();
  }
  return err.empty() ? "" : name + ": " + err;
}

void vtkMeshMarkWriter::WriteData()
{
  vtkSmartPointer<vtkPolyData> merged;
  vtkPolyData* input = meshmark::SurfaceOf(this, this->GetInput(), merged);
  if (!input || !this->FileName)
  {
    vtkErrorMacro(<< "no input or no file name");
    return;
  }
  const std::string err =
    WritePolyData(input, this->FileName, this->LikeFile ? this->LikeFile : "");
  if (!err.empty())
  {
    vtkErrorMacro(<< err);
    this->SetErrorCode(1);
  }
}
