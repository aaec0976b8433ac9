// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSincSmoothAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "polydata_access.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkWindowedSincPolyDataFilter.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkSincSmoothAttack);

bool vtkSincSmoothAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::SincSmooth(),
    { { "Iterations", static_cast<double>(this->Iterations) },
      { "PassBand", static_cast<double>(this->PassBand) } },
    context);
}

void vtkSincSmoothAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Iterations: " << this->Iterations << "\n";
  os << indent << "PassBand: " << this->PassBand << "\n";
}

void vtkSincSmoothAttack::Attack(vtkPolyData* input,
  const meshmark::TriMesh& mesh,
  vtkPolyData* output)
{
  vtkNew<vtkPolyData> tris;
  tris->ShallowCopy(meshmark::PolyDataFromTriangles(mesh));
  vtkNew<vtkWindowedSincPolyDataFilter> s;
  s->SetInputData(tris);
  s->SetNumberOfIterations(this->Iterations);
  s->SetPassBand(this->PassBand);
  s->NormalizeCoordinatesOn();
  s->BoundarySmoothingOff();
  s->NonManifoldSmoothingOn();
  s->FeatureEdgeSmoothingOff();
  s->Update();
  vtkPoints* p = s->GetOutput()->GetPoints();
  std::vector<double> xyz(mesh.xyz.size());
  for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i)
    p->GetPoint(i, &xyz[3 * static_cast<std::size_t>(i)]);
  meshmark::CopyWithPoints(input, xyz, output);
}
