// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkRemeshAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "cgal/cgal_mesh_ops.h"
#include "polydata_access.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkRemeshAttack);

bool vtkRemeshAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::Remesh(),
    { { "EdgeFactor", static_cast<double>(this->EdgeFactor) } },
    context);
}

void vtkRemeshAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "EdgeFactor: " << this->EdgeFactor << "\n";
}

void vtkRemeshAttack::Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output)
{
  (void)input;
  output->ShallowCopy(
    meshmark::PolyDataFromTriangles(meshmark::IsotropicRemesh(mesh.view(), this->EdgeFactor)));
}
