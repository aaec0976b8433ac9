// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkFastMarchingGeodesic.h"

#include "crypto/stage_key.h"

#include "mesh/array_names.h"

#include "geodesic_source.h"
#include "geometry/fast_marching.h"
#include "geometry/volume_moments.h"
#include "polydata_access.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkFastMarchingGeodesic);

vtkFastMarchingGeodesic::vtkFastMarchingGeodesic()
{
  this->SetNumberOfInputPorts(2);
}
vtkFastMarchingGeodesic::~vtkFastMarchingGeodesic() = default;

void vtkFastMarchingGeodesic::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SourceFace: " << this->SourceFace << "\n";
}

int vtkFastMarchingGeodesic::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  if (port == 0)
    meshmark::AcceptSurfaces(info);
  if (port == 1)
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkFastMarchingGeodesic::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  meshmark::SurfacePoint src;
  src.face = this->SourceFace;
  for (int k = 0; k < 3; ++k)
    src.point[static_cast<std::size_t>(k)] = this->SourcePoint[k];
  vtkPolyData* sourceInfo =
    inVec[1]->GetNumberOfInformationObjects() > 0 ? vtkPolyData::GetData(inVec[1]) : nullptr;
  if (sourceInfo)
  {
    vtkDataArray* f = sourceInfo->GetFieldData()->GetArray(meshmark::names::GeodesicSourceFace);
    vtkDataArray* p = sourceInfo->GetFieldData()->GetArray(meshmark::names::GeodesicSourcePoint);
    if (!f || !p)
    {
      vtkErrorMacro(<< "input port 1 is not the output of vtkGeodesicSource");
      return 0;
    }
    src.face = static_cast<meshmark::Index>(f->GetComponent(0, 0));
    for (int k = 0; k < 3; ++k)
      src.point[static_cast<std::size_t>(k)] = p->GetComponent(0, k);
  }
  else if (src.face < 0 && this->KeyAvailable())
  {
    try
    {
      this->ResolveKey();
      src = meshmark::FindGeodesicSource(
        mesh.view(), meshmark::ComputeMomentFrame(mesh.view()), this->Key)
              .source;
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro(<< e.what());
      return 0;
    }
  }
  if (src.face < 0 || static_cast<std::size_t>(src.face) >= mesh.num_faces())
  {
    vtkErrorMacro(<< "no source: connect vtkGeodesicSource, set SourceFace and SourcePoint, or "
                     "set a key");
    return 0;
  }
  meshmark::FastMarching fm(mesh.view(), this->UnfoldObtuse);
  const auto d = fm.Distances(src);
  this->NumberOfSplitAngles = static_cast<vtkIdType>(fm.NumSplits());
  output->ShallowCopy(input);
  meshmark::AddPointArrays(output, { { meshmark::names::GeodesicDistance, d } });
  return 1;
}
