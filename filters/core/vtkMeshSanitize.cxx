// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshSanitize.h"

#include "mesh_cleaning.h"
#include "mesh_geometry.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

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
  offsets.assign(1, 0);
  conn.clear();
  faceCell.clear();
  const vtkIdType polyBase = in->GetNumberOfVerts() + in->GetNumberOfLines();
  vtkIdType n;
  const vtkIdType* ids;
  vtkCellArray* polys = in->GetPolys();
  vtkIdType c = 0;
  for (polys->InitTraversal(); polys->GetNextCell(n, ids); ++c)
  {
    conn.insert(conn.end(), ids, ids + n);
    offsets.push_back(static_cast<meshmark::Index>(conn.size()));
    faceCell.push_back(polyBase + c);
  }
  const vtkIdType stripBase = polyBase + in->GetNumberOfPolys();
  vtkCellArray* strips = in->GetStrips();
  c = 0;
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
} // namespace

int vtkMeshSanitize::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkPolyData* input = vtkPolyData::GetData(inVec[0]);
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  *this->InputReport = meshmark::MeshReport();
  *this->OutputReport = meshmark::MeshReport();
  this->PointTargets.clear();
  if (!input || input->GetNumberOfPoints() == 0)
  {
    vtkErrorMacro(<< "the input mesh has no points");
    return 0;
  }
  std::vector<double> xyz(3 * static_cast<std::size_t>(input->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
    input->GetPoint(i, &xyz[3 * static_cast<std::size_t>(i)]);
  std::vector<meshmark::Index> offsets, conn;
  std::vector<vtkIdType> faceCell;
  CollectFaces(input, offsets, conn, faceCell);
  const meshmark::PolygonView view{
    xyz.data(), xyz.size() / 3, offsets.data(), conn.data(), offsets.size() - 1
  };
  meshmark::SanitizeResult res;
  try
  {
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
  for (vtkIdType i = 0; i < nv; ++i)
  {
    const vtkIdType src = static_cast<vtkIdType>(res.vertex_source[static_cast<std::size_t>(i)]);
    pts->SetPoint(i, input->GetPoint(src));
    outPD->CopyData(inPD, src, i);
  }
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
  for (vtkIdType f = 0; f < nf; ++f)
    outCD->CopyData(inCD, faceCell[static_cast<std::size_t>(res.face_source[f])], f);
  output->SetPoints(pts);
  output->SetPolys(polys);
  output->GetFieldData()->PassData(input->GetFieldData());

  std::vector<meshmark::Index> outOffsets(static_cast<std::size_t>(nf) + 1);
  for (std::size_t f = 0; f < outOffsets.size(); ++f)
    outOffsets[f] = static_cast<meshmark::Index>(3 * f);
  *this->OutputReport = meshmark::ComputeMeshReport(meshmark::PolygonView{ nullptr,
    static_cast<std::size_t>(nv),
    outOffsets.data(),
    res.tri.data(),
    static_cast<std::size_t>(nf) });
  this->UpdateProgress(1.0);
  return 1;
}
