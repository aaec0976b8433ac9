// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkReader.h"

#include "formats/file_policy.h"
#include "formats/gltf.h"
#include "formats/threemf.h"

#include "formats/mesh_formats.h"
#include "formats/mesh_readers.h"
#include "vtkMeshMarkErrorObserver.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLPolyDataReader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sys/stat.h>

vtkStandardNewMacro(vtkMeshMarkReader);

namespace
{
vtkIdType DefaultMaxVertices = static_cast<vtkIdType>(meshmark::ReadLimits::kDefaultMaxVertices);
vtkIdType DefaultMaxGzipMiB = static_cast<vtkIdType>(meshmark::ReadLimits::kDefaultMaxExpandedMiB);
} // namespace

void vtkMeshMarkReader::SetDefaultLimits(vtkIdType maxVertices, vtkIdType maxGzipMiB)
{
  DefaultMaxVertices = maxVertices;
  DefaultMaxGzipMiB = maxGzipMiB;
}

vtkMeshMarkReader::vtkMeshMarkReader()
  : MaxVertices(DefaultMaxVertices)
  , MaxGzipMiB(DefaultMaxGzipMiB)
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
  os << indent << "MaxVertices: " << this->MaxVertices << "\n";
  os << indent << "MaxGzipMiB: " << this->MaxGzipMiB << "\n";
}

const char* vtkMeshMarkReader::SupportedExtensions()
{
  return ".vtp .vtk .ply .ply.gz .obj .stl .off .off.gz .js .gltf .glb .drc .3mf";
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
  for (const char* f :
    { "vtp", "vtk", "ply", "obj", "stl", "off", "js", "gltf", "glb", "drc", "3mf" })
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

vtkSmartPointer<vtkCellArray> ToCells(const meshmark::CellList& c)
{
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(c.offsets.size()));
  std::copy(c.offsets.begin(), c.offsets.end(), offsets->GetPointer(0));
  conn->SetNumberOfValues(static_cast<vtkIdType>(c.conn.size()));
  std::copy(c.conn.begin(), c.conn.end(), conn->GetPointer(0));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, conn);
  return cells;
}

vtkSmartPointer<vtkPolyData> ToPolyData(const meshmark::MeshData& m)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  const auto np = static_cast<vtkIdType>(m.num_points());
  if (m.single_precision)
  {
    pts->SetDataTypeToFloat();
    pts->SetNumberOfPoints(np);
    auto* f = static_cast<float*>(pts->GetVoidPointer(0));
    for (std::size_t i = 0; i < m.xyz.size(); ++i)
      f[i] = static_cast<float>(m.xyz[i]);
  }
  else
  {
    pts->SetDataTypeToDouble();
    pts->SetNumberOfPoints(np);
    std::copy(m.xyz.begin(), m.xyz.end(), static_cast<double*>(pts->GetVoidPointer(0)));
  }
  pd->SetPoints(pts);
  if (m.verts.size())
    pd->SetVerts(ToCells(m.verts));
  if (m.lines.size())
    pd->SetLines(ToCells(m.lines));
  if (m.polys.size())
    pd->SetPolys(ToCells(m.polys));
  if (m.strips.size())
    pd->SetStrips(ToCells(m.strips));
  if (!m.normals.empty())
  {
    vtkNew<vtkFloatArray> n;
    n->SetName("Normals");
    n->SetNumberOfComponents(3);
    n->SetNumberOfTuples(np);
    std::copy(m.normals.begin(), m.normals.end(), n->GetPointer(0));
    pd->GetPointData()->SetNormals(n);
  }
  if (!m.uv.empty())
  {
    vtkNew<vtkFloatArray> t;
    t->SetName("TCoords");
    t->SetNumberOfComponents(2);
    t->SetNumberOfTuples(np);
    std::copy(m.uv.begin(), m.uv.end(), t->GetPointer(0));
    pd->GetPointData()->SetTCoords(t);
  }
  if (!m.colors.empty())
  {
    vtkNew<vtkUnsignedCharArray> c;
    c->SetName(m.color_components == 4 ? "RGBA" : "RGB");
    c->SetNumberOfComponents(m.color_components);
    c->SetNumberOfTuples(np);
    std::copy(m.colors.begin(), m.colors.end(), c->GetPointer(0));
    pd->GetPointData()->SetScalars(c);
  }
  if (!m.material_ids.empty())
  {
    // As VTK's OBJ reader names them: a cell array of material indices and
    // the names they index, in the field data.
    vtkNew<vtkIntArray> ids;
    ids->SetName("MaterialIds");
    ids->SetNumberOfValues(static_cast<vtkIdType>(m.material_ids.size()));
    std::copy(m.material_ids.begin(), m.material_ids.end(), ids->GetPointer(0));
    pd->GetCellData()->AddArray(ids);
    vtkNew<vtkStringArray> names;
    names->SetName("MaterialNames");
    for (const auto& n : m.material_names)
      names->InsertNextValue(n);
    pd->GetFieldData()->AddArray(names);
  }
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

constexpr double kMaxCoordinate = 1e30;
// The smallest extent (the bounding box's largest side) of a mesh read:
// powers of its lengths up to the sixth (moments, variances) must stay
// normal doubles. A cow scaled by 1e-300 embedded with exit 0 and read back at a
// BER of 0.5 (its squared norms were 0).
constexpr double kMinExtent = 1e-30;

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
    // Squares and cubes of coordinates (distances, volumes, curvatures)
    // must stay finite.
    if (std::fabs(p[0]) > kMaxCoordinate || std::fabs(p[1]) > kMaxCoordinate ||
        std::fabs(p[2]) > kMaxCoordinate)
      return "vertex " + std::to_string(i) + " has a coordinate beyond +-1e30 (no real object " +
             "is that large; volumes and curvatures of it would overflow)";
  }
  double b[6];
  pd->GetBounds(b);
  // The largest side, not the diagonal: squaring a side of 1e-300 gives 0.
  const double extent = std::max({ b[1] - b[0], b[3] - b[2], b[5] - b[4] });
  if (extent > 0 && extent < kMinExtent)
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", extent);
    return std::string("the mesh spans only ") + buf +
           " units (under 1e-30): its squared lengths would underflow; rescale it";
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
  if (!(this->MaxVertices >= 1 &&
        static_cast<std::uint64_t>(this->MaxVertices) <= meshmark::ReadLimits::kLargestMaxVertices))
  {
    vtkErrorMacro(<< "MaxVertices = " << this->MaxVertices << " is out of range (in [1, "
                  << meshmark::ReadLimits::kLargestMaxVertices << "])");
    return 0;
  }
  if (!(this->MaxGzipMiB >= 1 && static_cast<std::uint64_t>(this->MaxGzipMiB) <=
                                   meshmark::ReadLimits::kLargestMaxExpandedMiB))
  {
    vtkErrorMacro(<< "MaxGzipMiB = " << this->MaxGzipMiB << " is out of range (in [1, "
                  << meshmark::ReadLimits::kLargestMaxExpandedMiB << "])");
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
    meshmark::ReadLimits limits;
    limits.max_vertices = static_cast<std::uint64_t>(this->MaxVertices);
    limits.max_expanded_bytes = static_cast<std::uint64_t>(this->MaxGzipMiB) << 20;
    meshmark::DeclareInputFile(name, "the input mesh");
    std::string bytes = meshmark::ReadFileBytes(name);
    if (gz)
      bytes = meshmark::Gunzip(bytes, name, limits.max_expanded_bytes);
    if (fmt == "off")
      pd = ToPolyData(meshmark::ParseOff(bytes, name, limits));
    else if (fmt == "js")
      pd = ToPolyData(meshmark::ParseJsMesh(bytes, name, limits));
    else if (fmt == "ply")
      pd = ToPolyData(meshmark::ParsePly(bytes, name, limits));
    else if (fmt == "vtk")
      pd = ToPolyData(meshmark::ParseLegacyVtk(bytes, name, limits));
    else if (fmt == "stl")
      pd = ToPolyData(meshmark::ParseStl(bytes, name, limits));
    else if (fmt == "vtp")
    {
      // VTK's XML reader recurses once per nesting level, and allocates
      // what the file's counts and data headers say.
      meshmark::CheckVtp(bytes, name, limits);
      vtkNew<vtkXMLPolyDataReader> r;
      r->ReadFromInputStringOn();
      r->SetInputString(bytes);
      pd = RunVtkReader(r.Get(), error);
    }
    else if (fmt == "obj")
      pd = ToPolyData(meshmark::ParseObj(bytes, name, limits));
    else if (fmt == "gltf" || fmt == "glb")
      pd = ToPolyData(meshmark::ParseGltf(bytes, name, limits));
    else if (fmt == "drc")
      pd = ToPolyData(meshmark::ParseDraco(bytes, name, limits));
    else if (fmt == "3mf")
      pd = ToPolyData(meshmark::ParseThreeMf(bytes, name, limits));
  }
  catch (const std::bad_alloc&)
  {
    error = "not enough memory to read it (lower --max-vertices to refuse such files early)";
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
