// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSurfaceDistance.h"

#include "domain_check.h"
#include "metrics_params.h"

#include "mesh/array_names.h"

#include "closest_points.h"
#include "geometry/mesh_geometry.h"
#include "geometry/surface_sampling.h"
#include "polydata_access.h"

#include "vtkDoubleArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkSurfaceDistance);

void vtkSurfaceDistance::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfSamples: " << this->NumberOfSamples << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "MRMS: " << this->MRMS << " %\n";
  os << indent << "Hausdorff: " << this->Hausdorff << " %\n";
}

namespace
{
void RmsAndMax(const std::vector<double>& d, double& rms, double& mx)
{
  double s = 0;
  mx = 0;
  for (double v : d) // sequential: the same sum whatever the thread count
  {
    s += v * v;
    mx = std::max(mx, v);
  }
  rms = d.empty() ? 0 : std::sqrt(s / static_cast<double>(d.size()));
}
} // namespace

int vtkSurfaceDistance::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> dis;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  meshmark::TriMesh a, b;
  if (!meshmark::CheckDomains(this,
        meshmark::metrics_params::SurfaceDistance(),
        { { "NumberOfSamples", static_cast<double>(this->NumberOfSamples) },
          { "Seed", static_cast<double>(this->Seed) } }))
    return 0;
  if (!this->GetTriangles(inVec, a, b, dis))
    return 0;
  this->Diagonal = meshmark::BoundingBoxDiagonal(a.xyz.data(), a.num_vertices());
  const auto samplesA =
    meshmark::SampleSurface(a.view(), static_cast<std::size_t>(this->NumberOfSamples), this->Seed);
  const auto samplesB = meshmark::SampleSurface(b.view(),
    static_cast<std::size_t>(this->NumberOfSamples),
    static_cast<std::uint64_t>(this->Seed) + 1);
  this->UpdateProgress(0.1);
  // RMS over the area-uniform samples; the maxima also over the vertices
  // (as Metro samples vertices too): a maximum usually sits at a vertex.
  double rab, mab, rba, mba, vmax, unused;
  const meshmark::ClosestPoints onDistorted(b), onReference(a);
  RmsAndMax(onDistorted.Distances(samplesA), rab, mab);
  RmsAndMax(onDistorted.Distances(a.xyz), unused, vmax);
  mab = std::max(mab, vmax);
  this->UpdateProgress(0.5);
  RmsAndMax(onReference.Distances(samplesB), rba, mba);
  const auto vd = onReference.Distances(b.xyz);
  RmsAndMax(vd, unused, vmax);
  mba = std::max(mba, vmax);
  this->UpdateProgress(0.9);
  const double scale = this->Diagonal > 0 ? 100.0 / this->Diagonal : 0.0;
  this->RmsReferenceToDistorted = rab * scale;
  this->RmsDistortedToReference = rba * scale;
  this->MaxReferenceToDistorted = mab * scale;
  this->MaxDistortedToReference = mba * scale;
  this->MRMS = std::max(rab, rba) * scale;
  this->Hausdorff = std::max(mab, mba) * scale;

  output->ShallowCopy(dis);
  vtkNew<vtkDoubleArray> arr;
  arr->SetName(meshmark::names::SurfaceDistance);
  arr->SetNumberOfValues(static_cast<vtkIdType>(vd.size()));
  std::copy(vd.begin(), vd.end(), arr->GetPointer(0));
  output->GetPointData()->AddArray(arr);
  return 1;
}
