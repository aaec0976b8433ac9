// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkNormalConsistency.h"

#include "domain_check.h"
#include "normal_bins_params.h"

#include "mesh/array_names.h"

#include "geometry/mesh_geometry.h"
#include "geometry/normal_orientation.h"
#include "polydata_access.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkNormalConsistency);

vtkNormalConsistency::vtkNormalConsistency() = default;
vtkNormalConsistency::~vtkNormalConsistency() = default;

void vtkNormalConsistency::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Rule: " << (this->Rule == CONNECTIVITY ? "connectivity" : "centre") << "\n";
}

int vtkNormalConsistency::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkNormalConsistency::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  if (!meshmark::CheckDomains(this,
        meshmark::normal_bins_params::NormalConsistency(),
        { { "Rule", static_cast<double>(this->Rule) } }))
    return 0;
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  const meshmark::OrientationResult r = this->Rule == CONNECTIVITY
                                          ? meshmark::OrientByConnectivity(mesh.view())
                                          : meshmark::OrientFromCentre(mesh.view());
  this->NumberOfFlippedFaces = static_cast<vtkIdType>(r.flipped);
  this->NumberOfNearTangentFaces = static_cast<vtkIdType>(r.near_tangent);

  output->ShallowCopy(input);
  const meshmark::TriMesh oriented{ mesh.xyz, r.tri };
  const std::vector<double> unit = meshmark::UnitFaceNormals(oriented.view());
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkDoubleArray> normals;
  normals->SetName(meshmark::names::Normals);
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(static_cast<vtkIdType>(mesh.num_faces()));
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
  {
    const vtkIdType ids[3] = { static_cast<vtkIdType>(r.tri[3 * f]),
      static_cast<vtkIdType>(r.tri[3 * f + 1]),
      static_cast<vtkIdType>(r.tri[3 * f + 2]) };
    polys->InsertNextCell(3, ids);
    normals->SetTuple(static_cast<vtkIdType>(f), &unit[3 * f]);
  }
  output->SetPolys(polys);
  output->GetCellData()->AddArray(normals);
  auto count = [&](const char* name, std::size_t v)
  {
    vtkNew<vtkIdTypeArray> a;
    a->SetName(name);
    a->InsertNextValue(static_cast<vtkIdType>(v));
    output->GetFieldData()->AddArray(a);
  };
  count(meshmark::names::OrientationFlipped, r.flipped);
  count(meshmark::names::OrientationComponents, r.components);
  count(meshmark::names::OrientationNearTangent, r.near_tangent);
  return 1;
}
