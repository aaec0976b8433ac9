// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkWriter.h"

#include "mesh_formats.h"
#include "vtkMeshMarkErrorObserver.h"

#include "vtkCellArray.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkOBJWriter.h"
#include "vtkObjectFactory.h"
#include "vtkPLYWriter.h"
#include "vtkPolyData.h"
#include "vtkPolyDataWriter.h"
#include "vtkSTLWriter.h"
#include "vtkXMLPolyDataWriter.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <unistd.h>

vtkStandardNewMacro(vtkMeshMarkWriter);

vtkMeshMarkWriter::vtkMeshMarkWriter() = default;

vtkMeshMarkWriter::~vtkMeshMarkWriter()
{
  this->SetFileName(nullptr);
}

void vtkMeshMarkWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}

int vtkMeshMarkWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

const char* vtkMeshMarkWriter::SupportedExtensions()
{
  return ".vtp .vtk .ply .obj .stl .off";
}

std::string vtkMeshMarkWriter::FormatOf(const std::string& name)
{
  std::string lower = name;
  std::transform(lower.begin(),
    lower.end(),
    lower.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* f : { "vtp", "vtk", "ply", "obj", "stl", "off" })
  {
    const std::string ext = std::string(".") + f;
    if (lower.size() > ext.size() && lower.compare(lower.size() - ext.size(), ext.size(), ext) == 0)
      return f;
  }
  return "";
}

namespace
{
template<typename W>
std::string RunVtkWriter(W* w, vtkPolyData* pd, const std::string& file)
{
  vtkNew<vtkMeshMarkErrorObserver> obs;
  obs->Watch(w);
  w->SetInputData(pd);
  w->SetFileName(file.c_str());
  const int ok = w->Write();
  if (obs->HasError())
    return obs->GetErrors().front();
  if (!ok)
    return "the VTK writer failed";
  return "";
}

std::string WriteOff(vtkPolyData* pd, const std::string& file)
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
  std::ofstream out(file, std::ios::binary);
  out << meshmark::FormatOff(m);
  out.close();
  return out ? "" : std::string("write failed: ") + std::strerror(errno);
}
} // namespace

std::string vtkMeshMarkWriter::WritePolyData(vtkPolyData* pd, const std::string& name)
{
  const std::string fmt = FormatOf(name);
  if (!pd || pd->GetNumberOfPoints() == 0)
    return name + ": nothing to write (the mesh is empty)";
  if (fmt.empty())
    return name + ": unknown output extension (accepted: " + SupportedExtensions() + ")";
  // Temporary file beside the target, so the final rename stays on one
  // file system and is atomic.
  const auto slash = name.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : name.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? name : name.substr(slash + 1);
  const std::string tmp = dir + "." + base + ".tmp" + std::to_string(getpid()) + "." + fmt;
  std::string err;
  if (fmt == "vtp")
  {
    vtkNew<vtkXMLPolyDataWriter> w;
    w->SetDataModeToAppended();
    w->EncodeAppendedDataOff();
    w->SetCompressorTypeToZLib();
    err = RunVtkWriter(w.Get(), pd, tmp);
  }
  else if (fmt == "vtk")
  {
    vtkNew<vtkPolyDataWriter> w;
    w->SetFileTypeToBinary();
    err = RunVtkWriter(w.Get(), pd, tmp);
  }
  else if (fmt == "ply")
  {
    vtkNew<vtkPLYWriter> w;
    w->SetFileTypeToBinary();
    err = RunVtkWriter(w.Get(), pd, tmp);
  }
  else if (fmt == "obj")
  {
    vtkNew<vtkOBJWriter> w;
    err = RunVtkWriter(w.Get(), pd, tmp);
  }
  else if (fmt == "stl")
  {
    vtkNew<vtkSTLWriter> w;
    w->SetFileTypeToBinary();
    err = RunVtkWriter(w.Get(), pd, tmp);
  }
  else
    err = WriteOff(pd, tmp);
  if (err.empty() && std::rename(tmp.c_str(), name.c_str()) != 0)
    err = std::string("cannot rename the temporary file into place: ") + std::strerror(errno);
  if (!err.empty())
  {
    std::remove(tmp.c_str());
    return name + ": " + err;
  }
  return "";
}

void vtkMeshMarkWriter::WriteData()
{
  vtkPolyData* input = vtkPolyData::SafeDownCast(this->GetInput());
  if (!input || !this->FileName)
  {
    vtkErrorMacro(<< "no input or no file name");
    return;
  }
  const std::string err = WritePolyData(input, this->FileName);
  if (!err.empty())
  {
    vtkErrorMacro(<< err);
    this->SetErrorCode(1);
  }
}
