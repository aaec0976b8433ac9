// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkQuantizeAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "attacks/attack_geometry.h"
#include "polydata_access.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkQuantizeAttack);

bool vtkQuantizeAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::Quantize(),
    { { "Bits", static_cast<double>(this->Bits) } },
    context);
}

void vtkQuantizeAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Bits: " << this->Bits << "\n";
}

void vtkQuantizeAttack::Attack(vtkPolyData* input,
  const meshmark::TriMesh& mesh,
  vtkPolyData* output)
{
  std::vector<double> xyz = mesh.xyz;
  meshmark::Quantize(xyz.data(), mesh.num_vertices(), this->Bits);
  meshmark::CopyWithPoints(input, xyz, output);
}
