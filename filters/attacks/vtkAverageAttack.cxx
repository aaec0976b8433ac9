// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkAverageAttack.h"

#include "polydata_access.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <cmath>

vtkStandardNewMacro(vtkAverageAttack);

vtkAverageAttack::vtkAverageAttack()
{
  this->SetNumberOfInputPorts(2);
}

void vtkAverageAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Weight: " << this->Weight << "\n";
}

int vtkAverageAttack::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkAverageAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> aSurface;
  vtkPolyData* a = meshmark::InputSurface(this, inVec[0], aSurface);
  if (!a)
    return 0;
  vtkSmartPointer<vtkPolyData> bSurface;
  vtkPolyData* b = meshmark::InputSurface(this, inVec[1], bSurface);
  if (!b)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  if (!meshmark::CheckDomains(
        this, meshmark::attack_params::Average(), { { "Weight", this->Weight } }))
    return 0;
  if (!a || !b || !a->GetPoints() || !b->GetPoints())
  {
    vtkErrorMacro(<< "averaging needs two meshes");
    return 0;
  }
  const vtkIdType n = a->GetNumberOfPoints();
  if (b->GetNumberOfPoints() != n || b->GetNumberOfPolys() != a->GetNumberOfPolys())
  {
    vtkErrorMacro(<< "averaging needs two copies of the same model with the same vertices and "
                     "faces: "
                  << n << " vertices and " << a->GetNumberOfPolys() << " faces against "
                  << b->GetNumberOfPoints() << " and " << b->GetNumberOfPolys());
    return 0;
  }
  output->ShallowCopy(a);
  vtkNew<vtkPoints> pts;
  pts->SetDataType(a->GetPoints()->GetDataType());
  pts->SetNumberOfPoints(n);
  const double w = this->Weight;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    pts->SetPoint(
      i, (1 - w) * p[0] + w * q[0], (1 - w) * p[1] + w * q[1], (1 - w) * p[2] + w * q[2]);
  }
  output->SetPoints(pts);
  return 1;
}
