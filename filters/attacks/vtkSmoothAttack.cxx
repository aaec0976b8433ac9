// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSmoothAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "attacks/attack_geometry.h"
#include "polydata_access.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkSmoothAttack);

bool vtkSmoothAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::Smooth(),
    { { "Iterations", static_cast<double>(this->Iterations) },
      { "Lambda", static_cast<double>(this->Lambda) } },
    context);
}

void vtkSmoothAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Iterations: " << this->Iterations << "\n";
  os << indent << "Lambda: " << this->Lambda << "\n";
}

void vtkSmoothAttack::Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output)
{
  (void)input;
  std::vector<double> xyz = mesh.xyz;
  meshmark::LaplacianSmooth(xyz.data(), mesh.view(), this->Lambda, this->Iterations);
  meshmark::CopyWithPoints(input, xyz, output);
}
