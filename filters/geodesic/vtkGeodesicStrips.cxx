// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkGeodesicStrips.h"

#include "domain_check.h"
#include "geodesic_params.h"

#include "mesh/array_names.h"

#include "geodesic_watermark.h"
#include "geometry/mesh_geometry.h"
#include "polydata_access.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkGeodesicStrips);

vtkGeodesicStrips::vtkGeodesicStrips() = default;
vtkGeodesicStrips::~vtkGeodesicStrips() = default;

void vtkGeodesicStrips::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfStrips: " << this->NumberOfStrips << "\n";
  os << indent << "Trim: " << this->Trim << "\n";
}

int vtkGeodesicStrips::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkGeodesicStrips::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  if (!meshmark::CheckDomains(this,
        meshmark::geodesic_params::GeodesicStrips(),
        { { "NumberOfStrips", static_cast<double>(this->NumberOfStrips) },
          { "Trim", this->Trim } }))
    return 0;
  vtkDataArray* dist = input->GetPointData()->GetArray(meshmark::names::GeodesicDistance);
  if (!dist)
  {
    vtkErrorMacro(<< "the input has no GeodesicDistance point array (run vtkFastMarchingGeodesic)");
    return 0;
  }
  std::vector<double> d(static_cast<std::size_t>(dist->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < dist->GetNumberOfTuples(); ++i)
    d[static_cast<std::size_t>(i)] = dist->GetComponent(i, 0);
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  const meshmark::TriMeshView view = mesh.view();
  const auto s = meshmark::BuildGeodesicStrips(
    d, static_cast<std::size_t>(this->NumberOfStrips), this->Trim, &view);
  output->ShallowCopy(input);
  vtkNew<vtkIntArray> id;
  id->SetName(meshmark::names::StripId);
  id->SetNumberOfValues(static_cast<vtkIdType>(d.size()));
  for (std::size_t i = 0; i < d.size(); ++i)
    id->SetValue(static_cast<vtkIdType>(i), s.strip_of[i]);
  output->GetPointData()->AddArray(id);
  vtkNew<vtkDoubleArray> range;
  range->SetName(meshmark::names::GeodesicStripRange);
  range->InsertNextValue(s.dmin);
  range->InsertNextValue(s.dmax);
  output->GetFieldData()->AddArray(range);
  return 1;
}
