// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshoptSimplifyAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "attacks/attack_deployment.h"
#include "polydata_access.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkMeshoptSimplifyAttack);

bool vtkMeshoptSimplifyAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::MeshoptSimplify(),
    { { "Percent", static_cast<double>(this->Percent) } },
    context);
}

void vtkMeshoptSimplifyAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Percent: " << this->Percent << "\n";
}

void vtkMeshoptSimplifyAttack::Attack(vtkPolyData*,
  const meshmark::TriMesh& mesh,
  vtkPolyData* output)
{
  output->ShallowCopy(
    meshmark::PolyDataFromTriangles(meshmark::MeshoptSimplify(mesh, this->Percent)));
}
