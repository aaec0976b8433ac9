// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkReorderAttack.h"

#include "polydata_access.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "attacks/attack_reorder.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkReorderAttack);

void vtkReorderAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Seed: " << this->Seed << "\n";
}

int vtkReorderAttack::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkReorderAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  if (!meshmark::CheckDomains(
        this, meshmark::attack_params::Reorder(), { { "Seed", static_cast<double>(this->Seed) } }))
    return 0;
  if (!input->GetPoints() || input->GetNumberOfStrips() || input->GetNumberOfLines() ||
      input->GetNumberOfVerts())
  {
    vtkErrorMacro(<< "reordering needs a mesh of polygons only: run the sanitize stage first");
    return 0;
  }
  const vtkIdType nv = input->GetNumberOfPoints();
  const vtkIdType nf = input->GetNumberOfPolys();
  const auto r = meshmark::DrawReordering(
    this->Seed, static_cast<std::size_t>(nv), static_cast<std::size_t>(nf));
  std::vector<vtkIdType> newIndex(static_cast<std::size_t>(nv));
  vtkNew<vtkPoints> pts;
  pts->SetDataType(input->GetPoints()->GetDataType());
  pts->SetNumberOfPoints(nv);
  vtkPointData* outPD = output->GetPointData();
  outPD->CopyAllocate(input->GetPointData(), nv);
  for (vtkIdType i = 0; i < nv; ++i)
  {
    const auto old = static_cast<vtkIdType>(r.vertex_order[static_cast<std::size_t>(i)]);
    newIndex[static_cast<std::size_t>(old)] = i;
    pts->SetPoint(i, input->GetPoint(old));
    outPD->CopyData(input->GetPointData(), old, i);
  }
  vtkNew<vtkCellArray> polys;
  polys->AllocateEstimate(nf, 3);
  vtkCellData* outCD = output->GetCellData();
  outCD->CopyAllocate(input->GetCellData(), nf);
  std::vector<vtkIdType> ids;
  for (vtkIdType f = 0; f < nf; ++f)
  {
    const auto old = static_cast<vtkIdType>(r.face_order[static_cast<std::size_t>(f)]);
    vtkIdType n;
    const vtkIdType* cell;
    input->GetPolys()->GetCellAtId(old, n, cell);
    ids.assign(cell, cell + n);
    for (auto& id : ids)
      id = newIndex[static_cast<std::size_t>(id)];
    polys->InsertNextCell(n, ids.data());
    outCD->CopyData(input->GetCellData(), old, f);
  }
  output->SetPoints(pts);
  output->SetPolys(polys);
  output->GetFieldData()->PassData(input->GetFieldData());
  return 1;
}
