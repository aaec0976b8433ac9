// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkRestore.h"

#include "polydata_access.h"

#include "core_params.h"
#include "domain_check.h"

#include "vtkMeshSanitize.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkMeshMarkRestore);

vtkMeshMarkRestore::vtkMeshMarkRestore()
{
  this->SetNumberOfInputPorts(2);
}

void vtkMeshMarkRestore::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MergePoints: " << this->MergePoints << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
}

namespace
{
// Newell's normal of a polygon (its area vector, twice the area long).
void PolygonNormal(vtkPoints* pts, vtkIdType n, const vtkIdType* ids, double out[3])
{
  out[0] = out[1] = out[2] = 0;
  for (vtkIdType k = 0; k < n; ++k)
  {
    double a[3], b[3];
    pts->GetPoint(ids[k], a);
    pts->GetPoint(ids[(k + 1) % n], b);
    out[0] += (a[1] - b[1]) * (a[2] + b[2]);
    out[1] += (a[2] - b[2]) * (a[0] + b[0]);
    out[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
}

void Normalize(double v[3])
{
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (l > 0)
    for (int c = 0; c < 3; ++c)
      v[c] /= l;
}

// An array like `like` (its name and type, 3 components) holding vectors.
vtkSmartPointer<vtkDataArray> VectorArray(vtkDataArray* like, vtkIdType n)
{
  vtkSmartPointer<vtkDataArray> a;
  a.TakeReference(like->NewInstance());
  a->SetName(like->GetName());
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(n);
  return a;
}
} // namespace

int vtkMeshMarkRestore::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkMeshMarkRestore::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> originalSurface;
  vtkPolyData* original = meshmark::InputSurface(this, inVec[0], originalSurface);
  if (!original)
    return 0;
  vtkSmartPointer<vtkPolyData> markedSurface;
  vtkPolyData* marked = meshmark::InputSurface(this, inVec[1], markedSurface);
  if (!marked)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  if (!meshmark::CheckDomains(
        this, meshmark::core_params::Restore(), { { "MergeTolerance", this->MergeTolerance } }))
    return 0;
  if (!original || !marked || !original->GetPoints() || !marked->GetPoints())
  {
    vtkErrorMacro(<< "restoring needs the mesh as read (input 0) and its marked copy (input 1)");
    return 0;
  }
  // The sanitize stage's correspondence, recomputed on the mesh as read.
  vtkNew<vtkMeshSanitize> sanitize;
  sanitize->SetMergePoints(this->MergePoints);
  sanitize->SetMergeTolerance(this->MergeTolerance);
  sanitize->SetInputData(original);
  sanitize->Update();
  const std::vector<vtkIdType>& target = sanitize->GetPointTargets();
  auto* clean = vtkPolyData::SafeDownCast(sanitize->GetOutputDataObject(0));
  if (target.size() != static_cast<std::size_t>(original->GetNumberOfPoints()) || !clean ||
      clean->GetNumberOfPoints() != marked->GetNumberOfPoints())
  {
    vtkErrorMacro(<< "the marked copy (" << marked->GetNumberOfPoints()
                  << " points) is not the sanitized form of this mesh ("
                  << (clean ? clean->GetNumberOfPoints() : 0)
                  << " points): give restore the reader's output and the embedding's");
    return 0;
  }
  output->ShallowCopy(original);
  vtkNew<vtkPoints> pts;
  pts->DeepCopy(original->GetPoints());
  for (vtkIdType v = 0; v < original->GetNumberOfPoints(); ++v)
  {
    const vtkIdType t = target[static_cast<std::size_t>(v)];
    if (t >= 0)
      pts->SetPoint(v, marked->GetPoint(t));
  }
  output->SetPoints(pts);

  // Normals follow the moved points.
  vtkDataArray* pointNormals = original->GetPointData()->GetNormals();
  vtkDataArray* cellNormals = original->GetCellData()->GetNormals();
  if (pointNormals || cellNormals)
  {
    const vtkIdType np = original->GetNumberOfPoints();
    std::vector<double> acc(3 * static_cast<std::size_t>(np), 0.0);
    auto cn = cellNormals ? VectorArray(cellNormals, original->GetNumberOfCells()) : nullptr;
    const vtkIdType polyBase = original->GetNumberOfVerts() + original->GetNumberOfLines();
    vtkCellArray* polys = original->GetPolys();
    vtkIdType n;
    const vtkIdType* ids;
    vtkIdType c = 0;
    for (polys->InitTraversal(); polys->GetNextCell(n, ids); ++c)
    {
      double f[3];
      PolygonNormal(pts, n, ids, f);
      for (vtkIdType k = 0; k < n; ++k)
        for (int d = 0; d < 3; ++d)
          acc[3 * static_cast<std::size_t>(ids[k]) + static_cast<std::size_t>(d)] += f[d];
      if (cn)
      {
        Normalize(f);
        cn->SetTuple(polyBase + c, f);
      }
    }
    if (cn)
    {
      // Other cells (vertices, lines, strips) keep the normals they had.
      for (vtkIdType k = 0; k < original->GetNumberOfCells(); ++k)
        if (k < polyBase || k >= polyBase + original->GetNumberOfPolys())
          cn->SetTuple(k, cellNormals->GetTuple(k));
      vtkNew<vtkCellData> cd;
      cd->ShallowCopy(original->GetCellData());
      cd->SetNormals(cn);
      output->GetCellData()->ShallowCopy(cd);
    }
    if (pointNormals)
    {
      auto pn = VectorArray(pointNormals, np);
      for (vtkIdType v = 0; v < np; ++v)
      {
        double* a = &acc[3 * static_cast<std::size_t>(v)];
        if (a[0] == 0 && a[1] == 0 && a[2] == 0)
          pn->SetTuple(v, pointNormals->GetTuple(v)); // on no polygon: as it was
        else
        {
          Normalize(a);
          pn->SetTuple(v, a);
        }
      }
      vtkNew<vtkPointData> pd;
      pd->ShallowCopy(original->GetPointData());
      pd->SetNormals(pn);
      output->GetPointData()->ShallowCopy(pd);
    }
  }
  return 1;
}
