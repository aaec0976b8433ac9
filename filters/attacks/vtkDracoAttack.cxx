// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkDracoAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "attacks/attack_deployment.h"
#include "polydata_access.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkDracoAttack);

bool vtkDracoAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::Draco(),
    { { "Bits", static_cast<double>(this->Bits) } },
    context);
}

void vtkDracoAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Bits: " << this->Bits << "\n";
}

void vtkDracoAttack::Attack(vtkPolyData*, const meshmark::TriMesh& mesh, vtkPolyData* output)
{
  output->ShallowCopy(meshmark::PolyDataFromTriangles(meshmark::DracoRoundTrip(mesh, this->Bits)));
}
