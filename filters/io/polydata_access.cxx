// SPDX-License-Identifier: GPL-3.0-or-later
#include "polydata_access.h"

#include "vtkAlgorithm.h"
#include "vtkAppendPolyData.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationStringVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSetGet.h"
#include "vtkStringArray.h"

namespace meshmark
{
void AcceptSurfaces(vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
}

vtkPolyData* InputSurface(vtkObject* filter,
  vtkInformationVector* port,
  vtkSmartPointer<vtkPolyData>& merged)
{
  if (!port || port->GetNumberOfInformationObjects() == 0)
    return nullptr;
  return SurfaceOf(
    filter, port->GetInformationObject(0)->Get(vtkDataObject::DATA_OBJECT()), merged);
}

vtkPolyData* SurfaceOf(vtkObject* filter, vtkDataObject* data, vtkSmartPointer<vtkPolyData>& merged)
{
  if (vtkPolyData* pd = vtkPolyData::SafeDownCast(data))
    return pd;
  vtkCompositeDataSet* cd = vtkCompositeDataSet::SafeDownCast(data);
  if (!cd)
  {
    vtkErrorWithObjectMacro(
      filter, << "the input is not a surface (vtkPolyData or a multiblock of them)");
    return nullptr;
  }
  vtkNew<vtkAppendPolyData> append;
  int leaves = 0;
  vtkSmartPointer<vtkCompositeDataIterator> it;
  it.TakeReference(cd->NewIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
  {
    vtkDataObject* leaf = it->GetCurrentDataObject();
    auto* pd = vtkPolyData::SafeDownCast(leaf);
    if (!pd)
    {
      vtkErrorWithObjectMacro(filter,
        << "block " << it->GetCurrentFlatIndex() << " of the input is a "
        << (leaf ? leaf->GetClassName() : "null")
        << ", not a surface (vtkPolyData): extract its surface first");
      return nullptr;
    }
    if (pd->GetNumberOfPoints() == 0)
      continue;
    append->AddInputData(pd);
    ++leaves;
  }
  if (leaves == 0)
  {
    vtkErrorWithObjectMacro(filter, << "the input's blocks hold no surface");
    return nullptr;
  }
  append->Update();
  merged = vtkSmartPointer<vtkPolyData>::New();
  merged->ShallowCopy(append->GetOutput());
  return merged;
}

bool InputTriangles(vtkObject* filter, vtkPolyData* input, TriMesh& mesh)
{
  const std::string why = TrianglesFromPolyData(input, mesh);
  if (why.empty())
    return true;
  vtkErrorWithObjectMacro(filter, << why);
  return false;
}

std::string TrianglesFromPolyData(vtkPolyData* pd, TriMesh& mesh)
{
  if (!pd || pd->GetNumberOfPoints() == 0)
    return "the mesh has no points";
  if (pd->GetNumberOfStrips() > 0 || pd->GetNumberOfLines() > 0 || pd->GetNumberOfVerts() > 0)
    return "the mesh has cells other than triangles: run the sanitize stage first";
  vtkCellArray* polys = pd->GetPolys();
  const vtkIdType nf = polys->GetNumberOfCells();
  if (nf == 0)
    return "the mesh has no faces";
  if (polys->GetNumberOfConnectivityIds() != 3 * nf || !polys->IsHomogeneous())
    return "the mesh has faces that are not triangles: run the sanitize stage first";
  const vtkIdType np = pd->GetNumberOfPoints();
  mesh.xyz.resize(3 * static_cast<std::size_t>(np));
  vtkDataArray* p = pd->GetPoints()->GetData();
  if (p->GetDataType() == VTK_DOUBLE && p->GetNumberOfComponents() == 3)
  {
    const double* src = static_cast<const double*>(p->GetVoidPointer(0));
    std::copy(src, src + 3 * np, mesh.xyz.begin());
  }
  else
    for (vtkIdType i = 0; i < np; ++i)
      p->GetTuple(i, &mesh.xyz[3 * static_cast<std::size_t>(i)]);
  mesh.tri.resize(3 * static_cast<std::size_t>(nf));
  vtkDataArray* conn = polys->GetConnectivityArray();
  for (vtkIdType k = 0; k < 3 * nf; ++k)
    mesh.tri[static_cast<std::size_t>(k)] = static_cast<Index>(conn->GetTuple1(k));
  return "";
}

void CopyWithPoints(vtkPolyData* in, const std::vector<double>& xyz, vtkPolyData* out)
{
  out->ShallowCopy(in);
  vtkNew<vtkPoints> pts;
  pts->SetDataType(in->GetPoints()->GetDataType());
  const vtkIdType np = in->GetNumberOfPoints();
  pts->SetNumberOfPoints(np);
  for (vtkIdType i = 0; i < np; ++i)
    pts->SetPoint(i, &xyz[3 * static_cast<std::size_t>(i)]);
  out->SetPoints(pts);
}

std::vector<double> PointsOf(vtkPolyData* pd)
{
  const vtkIdType n = pd->GetNumberOfPoints();
  std::vector<double> xyz(3 * static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
    pd->GetPoint(i, &xyz[3 * static_cast<std::size_t>(i)]);
  return xyz;
}

vtkSmartPointer<vtkPolyData> PolyDataFromTriangles(const TriMesh& mesh)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(mesh.num_vertices()));
  std::copy(mesh.xyz.begin(), mesh.xyz.end(), static_cast<double*>(pts->GetVoidPointer(0)));
  const vtkIdType nf = static_cast<vtkIdType>(mesh.num_faces());
  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(nf + 1);
  for (vtkIdType f = 0; f <= nf; ++f)
    offsets->SetValue(f, 3 * f);
  conn->SetNumberOfValues(3 * nf);
  std::copy(mesh.tri.begin(), mesh.tri.end(), conn->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, conn);
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  return pd;
}
void AddPointArrays(vtkPolyData* pd,
  const std::vector<std::pair<std::string, std::vector<double>>>& arrays)
{
  for (const auto& [name, values] : arrays)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfValues(pd->GetNumberOfPoints());
    for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i)
      a->SetValue(
        i, static_cast<std::size_t>(i) < values.size() ? values[static_cast<std::size_t>(i)] : 0.0);
    pd->GetPointData()->AddArray(a);
  }
}
void AddCellArrays(vtkPolyData* pd,
  const std::vector<std::pair<std::string, std::vector<int>>>& arrays)
{
  for (const auto& [name, values] : arrays)
  {
    vtkNew<vtkIntArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfValues(pd->GetNumberOfCells());
    for (vtkIdType i = 0; i < pd->GetNumberOfCells(); ++i)
      a->SetValue(
        i, static_cast<std::size_t>(i) < values.size() ? values[static_cast<std::size_t>(i)] : -1);
    pd->GetCellData()->AddArray(a);
  }
}

void AddFieldValue(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}

void AddFieldInt(vtkFieldData* fd, const char* name, int value)
{
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}

void AddFieldText(vtkFieldData* fd, const char* name, const std::string& value)
{
  vtkNew<vtkStringArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}
} // namespace meshmark
