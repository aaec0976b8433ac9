// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkReader.h"

#include "mesh_file_checks.h"
#include "mesh_formats.h"
#include "vtkMeshMarkErrorObserver.h"

#include "vtkCellArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkObjectFactory.h"
#include "vtkPLYReader.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataReader.h"
#include "vtkSTLReader.h"
#include "vtkXMLPolyDataReader.h"

#include <algorithm>
#include <cmath>
#include <sys/stat.h>

vtkStandardNewMacro(vtkMeshMarkReader);

vtkMeshMarkReader::vtkMeshMarkReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkMeshMarkReader::~vtkMeshMarkReader()
{
  this->SetFileName(nullptr);
}

void vtkMeshMarkReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "RequireFaces: " << this->RequireFaces << "\n";
}

const char* vtkMeshMarkReader::SupportedExtensions()
{
  return ".vtp .vtk .ply .ply.gz .obj .stl .off .off.gz .js";
}

std::string vtkMeshMarkReader::FormatOf(const std::string& name, bool* gzipped)
{
  std::string lower = name;
  std::transform(lower.begin(),
    lower.end(),
    lower.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  auto ends = [&](const std::string& s)
  { return lower.size() >= s.size() && lower.compare(lower.size() - s.size(), s.size(), s) == 0; };
  const bool gz = ends(".gz");
  if (gzipped)
    *gzipped = gz;
  if (gz)
    lower.resize(lower.size() - 3);
  for (const char* f : { "vtp", "vtk", "ply", "obj", "stl", "off", "js" })
  {
    if (ends(std::string(".") + f))
    {
      const std::string fmt = f;
      // Only PLY and OFF are read through gzip here.
      if (gz && fmt != "ply" && fmt != "off")
        return "";
      return fmt;
    }
  }
  return "";
}

namespace
{
vtkSmartPointer<vtkPolyData> ToPolyData(const meshmark::PolygonMesh& m)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(m.num_vertices()));
  std::copy(m.xyz.begin(), m.xyz.end(), static_cast<double*>(pts->GetVoidPointer(0)));
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(m.offsets.size()));
  std::copy(m.offsets.begin(), m.offsets.end(), offsets->GetPointer(0));
  conn->SetNumberOfValues(static_cast<vtkIdType>(m.conn.size()));
  std::copy(m.conn.begin(), m.conn.end(), conn->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, conn);
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  return pd;
}

template<typename Reader>
vtkSmartPointer<vtkPolyData> RunVtkReader(Reader* reader, std::string& error)
{
  vtkNew<vtkMeshMarkErrorObserver> obs;
  obs->Watch(reader);
  // Legacy and XML readers also report through their internal parsers.
  reader->Update();
  if (obs->HasError())
  {
    error = obs->GetErrors().front();
    return nullptr;
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(reader->GetOutput());
  return out;
}

// Checks the structure every later stage relies on; returns "" when fine.
std::string Validate(vtkPolyData* pd, bool requireFaces)
{
  const vtkIdType np = pd->GetNumberOfPoints();
  if (np == 0)
    return "no points (empty, truncated or unreadable file)";
  const vtkIdType nfaces = pd->GetNumberOfPolys() + pd->GetNumberOfStrips();
  if (nfaces == 0 && requireFaces)
    return "no polygonal faces (" + std::to_string(np) + " points, " +
           std::to_string(pd->GetNumberOfLines()) + " lines, " +
           std::to_string(pd->GetNumberOfVerts()) + " vertex cells): MeshMark needs a surface mesh";
  for (vtkIdType i = 0; i < np; ++i)
  {
    double p[3];
    pd->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return "vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or Inf)";
  }
  for (vtkCellArray* cells : { pd->GetPolys(), pd->GetStrips() })
  {
    vtkDataArray* conn = cells->GetConnectivityArray();
    for (vtkIdType k = 0; k < conn->GetNumberOfValues(); ++k)
    {
      const auto id = static_cast<vtkIdType>(conn->GetTuple1(k));
      if (id < 0 || id >= np)
        return "a face uses vertex " + std::to_string(id) + ", but there are only " +
               std::to_string(np) + " vertices (corrupt file)";
    }
  }
  return "";
}
} // namespace

int vtkMeshMarkReader::RequestData(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outVec)
{
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  const std::string name = this->FileName ? this->FileName : "";
  if (name.empty())
  {
    vtkErrorMacro(<< "no input file name given");
    return 0;
  }
  bool gz = false;
  const std::string fmt = FormatOf(name, &gz);
  if (fmt.empty())
  {
    vtkErrorMacro(<< name << ": unknown file extension (accepted: " << SupportedExtensions()
                  << ")");
    return 0;
  }
  struct stat st;
  if (stat(name.c_str(), &st) != 0)
  {
    vtkErrorMacro(<< name << ": no such file");
    return 0;
  }
  if (S_ISDIR(st.st_mode))
  {
    vtkErrorMacro(<< name << ": is a directory, not a mesh file");
    return 0;
  }
  if (st.st_size == 0)
  {
    vtkErrorMacro(<< name << ": empty file");
    return 0;
  }

  vtkSmartPointer<vtkPolyData> pd;
  std::string error;
  try
  {
    if (fmt == "off" || fmt == "js" || fmt == "ply" || gz)
    {
      std::string bytes = meshmark::ReadFileBytes(name);
      if (gz)
        bytes = meshmark::Gunzip(bytes, name);
      if (fmt == "off")
        pd = ToPolyData(meshmark::ParseOff(bytes, name));
      else if (fmt == "js")
        pd = ToPolyData(meshmark::ParseJsMesh(bytes, name));
      else
      {
        // VTK 9.1's PLY reader crashes on truncated files: check first.
        meshmark::CheckPlyComplete(bytes, name);
        vtkNew<vtkPLYReader> r;
        r->ReadFromInputStringOn();
        r->SetInputString(bytes);
        pd = RunVtkReader(r.Get(), error);
      }
    }
    else if (fmt == "vtp")
    {
      vtkNew<vtkXMLPolyDataReader> r;
      r->SetFileName(name.c_str());
      pd = RunVtkReader(r.Get(), error);
    }
    else if (fmt == "vtk")
    {
      vtkNew<vtkPolyDataReader> r;
      r->SetFileName(name.c_str());
      if (!r->IsFilePolyData())
        error = "not a legacy VTK polydata file";
      else
        pd = RunVtkReader(r.Get(), error);
    }
    else if (fmt == "obj")
    {
      // VTK's OBJ reader takes unparseable coordinates ("inf") as numbers.
      meshmark::CheckObjVertices(meshmark::ReadFileBytes(name), name);
      vtkNew<vtkOBJReader> r;
      r->SetFileName(name.c_str());
      pd = RunVtkReader(r.Get(), error);
    }
    else if (fmt == "stl")
    {
      vtkNew<vtkSTLReader> r;
      r->SetFileName(name.c_str());
      pd = RunVtkReader(r.Get(), error);
    }
  }
  catch (const std::exception& e)
  {
    error = e.what();
    // Kernel messages already start with the file name.
    if (error.rfind(name, 0) == 0)
      error = error.substr(name.size() + (error.size() > name.size() + 1 ? 2 : 0));
  }
  if (error.empty() && pd)
    error = Validate(pd, this->RequireFaces);
  if (!error.empty() || !pd)
  {
    vtkErrorMacro(<< name << ": " << (error.empty() ? "cannot read" : error));
    return 0;
  }
  output->ShallowCopy(pd);
  return 1;
}
