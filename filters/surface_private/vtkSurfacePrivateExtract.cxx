// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSurfacePrivateExtract.h"

#include "method_domains.h"

#include "mesh/array_names.h"
#include "private_record.h"
#include "smp_parallel.h"

#include "geometry/mesh_geometry.h"
#include "geometry/registration.h"
#include "records/owner_record.h"
#include "surface_private.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkSurfacePrivateExtract);

bool vtkSurfacePrivateExtract::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Extract,
           { { "MaxOffsetPercent", static_cast<double>(this->MaxOffsetPercent) } });
}

vtkSurfacePrivateExtract::vtkSurfacePrivateExtract()
{
  this->NumberOfBits = 0; // the record's
}
vtkSurfacePrivateExtract::~vtkSurfacePrivateExtract() = default;

void vtkSurfacePrivateExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaxOffsetPercent: " << this->MaxOffsetPercent << "\n";
}

std::vector<vtkMeshMarkExtractFilter::ExtraResult> vtkSurfacePrivateExtract::GetExtraResults() const
{
  return { { meshmark::names::SurfacePatchesRead, "patches_read", double(this->PatchesRead), true },
    { meshmark::names::SurfaceSamplesMet, "samples_met", this->SamplesMet, false } };
}

vtkMeshMarkExtractFilter::ExtractOutput vtkSurfacePrivateExtract::ExtractBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  std::size_t nbits)
{
  using namespace meshmark;
  const SurfacePrivateRecord rec = this->ReadRecord(
    nbits,
    [&](const std::string& text) { return ReadSurfaceRecord(text, this->Key); },
    [](const SurfacePrivateRecord& r) { return r.strength; });
  const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
  std::vector<double> p = this->RegisterSuspect(xyz, tri, rec.reference);
  const SurfacePrivateReading r = SurfacePrivateRead(TriMeshView{ p.data(), nv, tri.data(), nf },
    rec,
    this->Key,
    this->MaxOffsetPercent / 100 * rec.reference.diagonal,
    SMPParallelFor(1));
  this->PatchesRead = static_cast<int>(r.patches_read);
  this->SamplesMet = static_cast<double>(r.samples_met);
  if (r.patches_read == 0)
    vtkWarningMacro(<< "no recorded sample meets the suspect's surface (cropped away, or "
                       "another model): every bit reads 0");
  ExtractOutput out;
  out.soft = r.soft;
  out.vertex_bin = r.patch_of;
  out.region_array = names::SurfacePatch;
  return out;
}
