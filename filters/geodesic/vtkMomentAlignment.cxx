// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMomentAlignment.h"

#include "domain_check.h"
#include "geodesic_params.h"

#include "mesh/array_names.h"

#include "geometry/mesh_geometry.h"
#include "geometry/volume_moments.h"
#include "polydata_access.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkMomentAlignment);

vtkMomentAlignment::vtkMomentAlignment() = default;
vtkMomentAlignment::~vtkMomentAlignment() = default;

void vtkMomentAlignment::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Domain: " << this->Domain << "\n";
  os << indent << "Inverse: " << this->Inverse << "\n";
}

int vtkMomentAlignment::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkMomentAlignment::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  if (!meshmark::CheckDomains(this,
        meshmark::geodesic_params::MomentDomain(),
        { { "Domain", static_cast<double>(this->Domain) } }))
    return 0;
  std::vector<double> xyz = meshmark::PointsOf(input);
  const std::size_t n = xyz.size() / 3;
  if (this->Inverse)
  {
    vtkDataArray* m = input->GetFieldData()->GetArray(meshmark::names::AlignmentMatrix);
    if (!m || m->GetNumberOfTuples() * m->GetNumberOfComponents() != 16)
    {
      vtkErrorMacro(<< "inverse alignment: the input has no AlignmentMatrix field data");
      return 0;
    }
    double M[16];
    const int nc = m->GetNumberOfComponents();
    for (int i = 0; i < 16; ++i)
      M[i] = m->GetComponent(i / nc, i % nc);
    // y = R x + t  ->  x = R^T (y - t), R orthonormal.
    for (std::size_t i = 0; i < n; ++i)
    {
      double y[3];
      for (int r = 0; r < 3; ++r)
        y[r] = xyz[3 * i + r] - M[4 * r + 3];
      for (int k = 0; k < 3; ++k)
        xyz[3 * i + k] = M[k] * y[0] + M[4 + k] * y[1] + M[8 + k] * y[2];
    }
    meshmark::CopyWithPoints(input, xyz, output);
    output->GetFieldData()->RemoveArray(meshmark::names::AlignmentMatrix);
    return 1;
  }
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  meshmark::MomentFrame f;
  try
  {
    f =
      meshmark::ComputeMomentFrame(mesh.view(), static_cast<meshmark::MomentDomain>(this->Domain));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  if (!f.closed && !f.surface_moments)
    vtkWarningMacro(<< "the mesh is not closed: " << f.closing_faces
                    << " cone triangles close its holes for the moments");
  const auto M = f.Matrix();
  meshmark::ApplyAffine(M, xyz);
  meshmark::CopyWithPoints(input, xyz, output);
  vtkNew<vtkDoubleArray> matrix, skew, mass;
  matrix->SetName(meshmark::names::AlignmentMatrix);
  for (double v : M)
    matrix->InsertNextValue(v);
  skew->SetName(meshmark::names::AlignmentSkewness);
  for (double v : f.skewness)
    skew->InsertNextValue(v);
  mass->SetName(meshmark::names::AlignmentMass);
  mass->InsertNextValue(f.mass);
  vtkNew<vtkIntArray> surface;
  surface->SetName(meshmark::names::AlignmentSurfaceMoments);
  surface->InsertNextValue(f.surface_moments ? 1 : 0);
  output->GetFieldData()->AddArray(matrix);
  output->GetFieldData()->AddArray(skew);
  output->GetFieldData()->AddArray(mass);
  output->GetFieldData()->AddArray(surface);
  return 1;
}
