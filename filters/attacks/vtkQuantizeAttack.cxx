// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkQuantizeAttack.h"

#include "attacks/attack_geometry.h"
#include "polydata_access.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkQuantizeAttack);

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
