// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSimplifyAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "cgal/cgal_mesh_ops.h"
#include "polydata_access.h"
#include "vtkNew.h"
#include "vtkQuadricDecimation.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkSimplifyAttack);

bool vtkSimplifyAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::Simplify(),
    { { "Percent", static_cast<double>(this->Percent) },
      { "Method", static_cast<double>(this->Method) } },
    context);
}

void vtkSimplifyAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Percent: " << this->Percent << "\n";
  os << indent << "Method: " << (this->Method == 0 ? "QEM" : "Lindstrom-Turk") << "\n";
}

void vtkSimplifyAttack::Attack(vtkPolyData* input,
  const meshmark::TriMesh& mesh,
  vtkPolyData* output)
{
  if (this->Method == 1)
  {
    output->ShallowCopy(
      meshmark::PolyDataFromTriangles(meshmark::LindstromTurkSimplify(mesh.view(), this->Percent)));
    return;
  }
  vtkNew<vtkPolyData> tris;
  tris->ShallowCopy(meshmark::PolyDataFromTriangles(mesh));
  vtkNew<vtkQuadricDecimation> d;
  d->SetInputData(tris);
  d->SetTargetReduction(this->Percent / 100.0);
  d->Update();
  (void)input;
  output->ShallowCopy(d->GetOutput());
}
