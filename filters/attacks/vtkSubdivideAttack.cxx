// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSubdivideAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "cgal/cgal_mesh_ops.h"
#include "polydata_access.h"
#include "vtkLinearSubdivisionFilter.h"
#include "vtkLoopSubdivisionFilter.h"
#include "vtkMeshMarkErrorObserver.h"

#include "vtkNew.h"
#include "vtkSmartPointer.h"
#include <stdexcept>
#include <string>

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkSubdivideAttack);

bool vtkSubdivideAttack::CheckProperties(const std::string& context)
{
  return meshmark::CheckDomains(this,
    meshmark::attack_params::Subdivide(),
    { { "Scheme", static_cast<double>(this->Scheme) } },
    context);
}

void vtkSubdivideAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scheme: " << this->Scheme << "\n";
}

void vtkSubdivideAttack::Attack(vtkPolyData* input,
  const meshmark::TriMesh& mesh,
  vtkPolyData* output)
{
  (void)input;
  if (this->Scheme == 2)
  {
    output->ShallowCopy(meshmark::PolyDataFromTriangles(meshmark::Sqrt3Subdivide(mesh.view())));
    return;
  }
  vtkNew<vtkPolyData> tris;
  tris->ShallowCopy(meshmark::PolyDataFromTriangles(mesh));
  vtkSmartPointer<vtkSubdivisionFilter> s;
  if (this->Scheme == 0)
    s = vtkSmartPointer<vtkLinearSubdivisionFilter>::New();
  else
    s = vtkSmartPointer<vtkLoopSubdivisionFilter>::New();
  s->SetNumberOfSubdivisions(1);
  s->SetInputData(tris);
  // VTK's subdivision filters refuse non-manifold meshes with an empty
  // output (and a message of their own): an error of this attack, said so.
  vtkNew<vtkMeshMarkErrorObserver> errors;
  errors->Watch(s);
  s->Update();
  if (!s->GetOutput() || s->GetOutput()->GetNumberOfPoints() == 0)
    throw std::runtime_error(
      std::string(this->Scheme == 0 ? "midpoint" : "Loop") +
      " subdivision (VTK) refuses this mesh" +
      (errors->HasError() ? ": " + errors->GetErrors().front() : std::string(" (non-manifold?)")));
  output->ShallowCopy(s->GetOutput());
}
