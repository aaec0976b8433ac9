// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkGeodesicSource.h"

#include "domain_check.h"
#include "geodesic_params.h"

#include "crypto/stage_key.h"

#include "mesh/array_names.h"

#include "geodesic_source.h"
#include "polydata_access.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkGeodesicSource);

vtkGeodesicSource::vtkGeodesicSource() = default;
vtkGeodesicSource::~vtkGeodesicSource() = default;

void vtkGeodesicSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Domain: " << this->Domain << "\n";
}

int vtkGeodesicSource::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkGeodesicSource::RequestData(vtkInformation*,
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
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  meshmark::SourceSearch s;
  try
  {
    this->ResolveKey();
    const auto frame =
      meshmark::ComputeMomentFrame(mesh.view(), static_cast<meshmark::MomentDomain>(this->Domain));
    s = meshmark::FindGeodesicSource(mesh.view(), frame, this->Key);
    if (const std::string w = meshmark::SymmetryWarning(frame); !w.empty())
      vtkWarningMacro(<< w);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->InsertNextPoint(s.source.point.data());
  vtkNew<vtkCellArray> verts;
  verts->InsertNextCell(1);
  verts->InsertCellPoint(0);
  output->SetPoints(pts);
  output->SetVerts(verts);
  vtkNew<vtkIdTypeArray> face;
  face->SetName(meshmark::names::GeodesicSourceFace);
  face->InsertNextValue(s.source.face);
  vtkNew<vtkDoubleArray> point;
  point->SetName(meshmark::names::GeodesicSourcePoint);
  point->SetNumberOfComponents(3);
  point->InsertNextTuple(s.source.point.data());
  vtkNew<vtkIntArray> attempts;
  attempts->SetName(meshmark::names::GeodesicSourceAttempts);
  attempts->InsertNextValue(s.attempts);
  output->GetFieldData()->AddArray(face);
  output->GetFieldData()->AddArray(point);
  output->GetFieldData()->AddArray(attempts);
  return 1;
}
