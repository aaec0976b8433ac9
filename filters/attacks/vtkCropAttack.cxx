// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkCropAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "attacks/attack_geometry.h"
#include "polydata_access.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkCropAttack);

bool vtkCropAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::Crop(),
    { { "Percent", static_cast<double>(this->Percent) } },
    context);
}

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
