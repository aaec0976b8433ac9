// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkCropAttack.h"

#include "attacks/attack_geometry.h"
#include "polydata_access.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkCropAttack);

void vtkCropAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Percent: " << this->Percent << "\n";
}

void vtkCropAttack::Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output)
{
  (void)input;
  output->ShallowCopy(
    meshmark::PolyDataFromTriangles(meshmark::CropByPlane(mesh.view(), this->Percent, this->Seed)));
}
