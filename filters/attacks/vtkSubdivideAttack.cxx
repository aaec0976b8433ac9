// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSubdivideAttack.h"

#include "MeshMarkPolyDataAccess.h"
#include "cgal_mesh_ops.h"
#include "vtkLinearSubdivisionFilter.h"
#include "vtkLoopSubdivisionFilter.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkSubdivideAttack);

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
  s->Update();
  output->ShallowCopy(s->GetOutput());
}
