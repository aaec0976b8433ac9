// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshSanitize.h"

#include "polydata_access.h"

#include "core_params.h"
#include "domain_check.h"

#include "geometry/mesh_geometry.h"
#include "mesh/mesh_cleaning.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkMeshSanitize);

vtkMeshSanitize::vtkMeshSanitize()
  : InputReport(new meshmark::MeshReport)
  , OutputReport(new meshmark::MeshReport)
{
}

vtkMeshSanitize::~vtkMeshSanitize() = default;

const meshmark::MeshReport& vtkMeshSanitize::GetInputReport() const
{
  return *this->InputReport;
}
const meshmark::MeshReport& vtkMeshSanitize::GetOutputReport() const
{
  return *this->OutputReport;
}

void vtkMeshSanitize::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MergePoints: " << this->MergePoints << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
  os << indent << "DropDuplicateFaces: " << this->DropDuplicateFaces << "\n";
  os << indent << "ComputeReports: " << this->ComputeReports << "\n";
}

namespace
{
// Polygons and triangle strips as one polygon list; strips become triangles.
// faceCell[f] = index of the input cell (in vtkPolyData's cell order) of f.
void CollectFaces(vtkPolyData* in,
  std::vector<meshmark::Index>& offsets,
  std::vector<meshmark::Index>& conn,
  std::vector<vtkIdType>& faceCell)
{
  const vtkIdType polyBase = in->GetNumberOfVerts() + in->GetNumberOfLines();
  vtkCellArray* polys = in->GetPolys();
  const vtkIdType np = polys->GetNumberOfCells();
  // The polygons' offsets and connectivity, read as arrays rather than cell
  // by cell.
  offsets.resize(static_cast<std::size_t>(np) + 1);
  conn.resize(static_cast<std::size_t>(polys->GetNumberOfConnectivityIds()));
  const auto copy = [](auto* array, std::vector<meshmark::Index>& to)
  {
    const auto* p = array->GetPointer(0);
    for (std::size_t k = 0; k < to.size(); ++k)
      to[k] = static_cast<meshmark::Index>(p[k]);
  };
  if (np == 0)
    conn.clear();
  else if (polys->IsStorage64Bit())
  {
    copy(polys->GetOffsetsArray64(), offsets);
    copy(polys->GetConnectivityArray64(), conn);
  }
  else
  {
    copy(polys->GetOffsetsArray32(), offsets);
    copy(polys->GetConnectivityArray32(), conn);
  }
  faceCell.resize(static_cast<std::size_t>(np));
  for (vtkIdType c = 0; c < np; ++c)
    faceCell[static_cast<std::size_t>(c)] = polyBase + c;
  vtkIdType n;
  const vtkIdType* ids;
  const vtkIdType stripBase = polyBase + in->GetNumberOfPolys();
  vtkCellArray* strips = in->GetStrips();
  vtkIdType c = 0;
  for (strips->InitTraversal(); strips->GetNextCell(n, ids); ++c)
  {
    for (vtkIdType k = 0; k + 2 < n; ++k)
    {
      // Alternate the winding so that all triangles keep one orientation.
      if (k % 2 == 0)
        conn.insert(conn.end(), { ids[k], ids[k + 1], ids[k + 2] });
      else
        conn.insert(conn.end(), { ids[k + 1], ids[k], ids[k + 2] });
      offsets.push_back(static_cast<meshmark::Index>(conn.size()));
      faceCell.push_back(stripBase + c);
    }
  }
}
// The points as 3 doubles each; float and double arrays are read directly.
std::vector<double> PointsAsDoubles(vtkDataArray* points)
{
  std::vector<double> xyz(3 * static_cast<std::size_t>(points->GetNumberOfTuples()));
  const auto copy = [&](const auto* p) { std::copy(p, p + xyz.size(), xyz.begin()); };
  if (auto* f = vtkFloatArray::FastDownCast(points))
    copy(f->GetPointer(0));
  else if (auto* d = vtkDoubleArray::FastDownCast(points))
    copy(d->GetPointer(0));
  else
    for (vtkIdType i = 0; i < points->GetNumberOfTuples(); ++i)
      points->GetTuple(i, &xyz[3 * static_cast<std::size_t>(i)]);
  return xyz;
}

// out[i] = in[source[i]] for the 3-component point arrays; float and double
// arrays directly.
void GatherPoints(vtkDataArray* in, const std::vector<meshmark::Index>& source, vtkDataArray* out)
{
  const auto gather = [&](const auto* from, auto* to)
  {
    for (std::size_t i = 0; i < source.size(); ++i)
      for (std::size_t k = 0; k < 3; ++k)
        to[3 * i + k] = from[3 * static_cast<std::size_t>(source[i]) + k];
  };
  auto* fi = vtkFloatArray::FastDownCast(in);
  auto* fo = vtkFloatArray::FastDownCast(out);
  auto* di = vtkDoubleArray::FastDownCast(in);
  auto* dout = vtkDoubleArray::FastDownCast(out);
  if (fi && fo)
    gather(fi->GetPointer(0), fo->GetPointer(0));
  else if (di && dout)
    gather(di->GetPointer(0), dout->GetPointer(0));
  else
    for (std::size_t i = 0; i < source.size(); ++i)
      out->SetTuple(static_cast<vtkIdType>(i), static_cast<vtkIdType>(source[i]), in);
}
} // namespace

int vtkMeshSanitize::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkMeshSanitize::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  *this->InputReport = meshmark::MeshReport();
  *this->OutputReport = meshmark::MeshReport();
  this->PointTargets.clear();
  if (!meshmark::CheckDomains(
        this, meshmark::core_params::Sanitize(), { { "MergeTolerance", this->MergeTolerance } }))
    return 0;
  if (!input || input->GetNumberOfPoints() == 0)
  {
    vtkErrorMacro(<< "the input mesh has no points");
    return 0;
  }
  std::vector<double> xyz = PointsAsDoubles(input->GetPoints()->GetData());
  std::vector<meshmark::Index> offsets, conn;
  std::vector<vtkIdType> faceCell;
  CollectFaces(input, offsets, conn, faceCell);
  const meshmark::PolygonView view{
    xyz.data(), xyz.size() / 3, offsets.data(), conn.data(), offsets.size() - 1
  };
  meshmark::SanitizeResult res;
  try
  {
    if (this->ComputeReports)
      *this->InputReport = meshmark::ComputeMeshReport(view);
    this->UpdateProgress(0.3);
    meshmark::SanitizeOptions opt;
    opt.merge_points = this->MergePoints;
    opt.merge_tolerance =
      this->MergeTolerance * meshmark::BoundingBoxDiagonal(xyz.data(), xyz.size() / 3);
    opt.drop_duplicates = this->DropDuplicateFaces;
    res = meshmark::SanitizeMesh(view, opt);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  this->UpdateProgress(0.7);
  if (res.tri.empty())
  {
    vtkErrorMacro(<< "no valid triangle is left after removing degenerate faces");
    return 0;
  }

  this->PointTargets.assign(res.vertex_target.begin(), res.vertex_target.end());
  const vtkIdType nv = static_cast<vtkIdType>(res.vertex_source.size());
  vtkNew<vtkPoints> pts;
  pts->SetDataType(input->GetPoints()->GetDataType());
  pts->SetNumberOfPoints(nv);
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  outPD->CopyAllocate(inPD, nv);
  GatherPoints(input->GetPoints()->GetData(), res.vertex_source, pts->GetData());
  if (inPD->GetNumberOfArrays() > 0)
    for (vtkIdType i = 0; i < nv; ++i)
      outPD->CopyData(
        inPD, static_cast<vtkIdType>(res.vertex_source[static_cast<std::size_t>(i)]), i);
  const vtkIdType nf = static_cast<vtkIdType>(res.face_source.size());
  vtkNew<vtkIdTypeArray> offArr, connArr;
  offArr->SetNumberOfValues(nf + 1);
  for (vtkIdType f = 0; f <= nf; ++f)
    offArr->SetValue(f, 3 * f);
  connArr->SetNumberOfValues(3 * nf);
  std::copy(res.tri.begin(), res.tri.end(), connArr->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offArr, connArr);
  vtkCellData* inCD = input->GetCellData();
  vtkCellData* outCD = output->GetCellData();
  outCD->CopyAllocate(inCD, nf);
  if (inCD->GetNumberOfArrays() > 0)
    for (vtkIdType f = 0; f < nf; ++f)
      outCD->CopyData(inCD, faceCell[static_cast<std::size_t>(res.face_source[f])], f);
  output->SetPoints(pts);
  output->SetPolys(polys);
  output->GetFieldData()->PassData(input->GetFieldData());

  // Nothing removed, merged or triangulated: the output's topology is the
  // input's.
  const bool unchanged = res.degenerate_removed == 0 && res.duplicates_removed == 0 &&
                         res.unreferenced_removed == 0 && res.vertices_merged == 0 &&
                         res.polygons_triangulated == 0;
  if (this->ComputeReports && unchanged)
    *this->OutputReport = *this->InputReport;
  else if (this->ComputeReports)
  {
    std::vector<meshmark::Index> outOffsets(static_cast<std::size_t>(nf) + 1);
    for (std::size_t f = 0; f < outOffsets.size(); ++f)
      outOffsets[f] = static_cast<meshmark::Index>(3 * f);
    const std::vector<double> outXyz = PointsAsDoubles(pts->GetData());
    *this->OutputReport = meshmark::ComputeMeshReport(meshmark::PolygonView{ outXyz.data(),
      static_cast<std::size_t>(nv),
      outOffsets.data(),
      res.tri.data(),
      static_cast<std::size_t>(nf) });
  }
  this->UpdateProgress(1.0);
  return 1;
}
