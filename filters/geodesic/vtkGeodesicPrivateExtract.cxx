// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkGeodesicPrivateExtract.h"

#include "method_domains.h"

#include "mesh/array_names.h"
#include "private_record.h"

#include "geodesic_private.h"
#include "geometry/mesh_geometry.h"
#include "geometry/registration.h"
#include "records/owner_record.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkGeodesicPrivateExtract);

bool vtkGeodesicPrivateExtract::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Extract,
           { { "MaxSourceOffsetPercent", static_cast<double>(this->MaxSourceOffsetPercent) },
             { "SourceSearch", static_cast<double>(this->SourceSearch) } });
}

vtkGeodesicPrivateExtract::vtkGeodesicPrivateExtract()
{
  this->NumberOfBits = 0; // the record's
}
vtkGeodesicPrivateExtract::~vtkGeodesicPrivateExtract() = default;

void vtkGeodesicPrivateExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaxSourceOffsetPercent: " << this->MaxSourceOffsetPercent << "\n";
  os << indent << "SourceSearch: " << this->SourceSearch << "\n";
}

std::vector<vtkMeshMarkExtractFilter::ExtraResult> vtkGeodesicPrivateExtract::GetExtraResults()
  const
{
  return {
    { meshmark::names::GeodesicRegionsRead, "regions_read", double(this->RegionsRead), true }
  };
}

vtkMeshMarkExtractFilter::ExtractOutput vtkGeodesicPrivateExtract::ExtractBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  std::size_t nbits)
{
  using namespace meshmark;
  const GeodesicPrivateRecord rec = this->ReadRecord(
    nbits,
    [&](const std::string& text) { return ReadGeodesicRecord(text, this->Key); },
    [](const GeodesicPrivateRecord& r) { return r.strength; });
  const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
  const std::vector<double> p = this->RegisterSuspect(xyz, tri, rec.reference);
  GeodesicOptions o;
  o.statistic = HistogramStatistic::Variance;
  o.strength = this->StrengthUsed;
  o.trim = rec.trim;
  const GeodesicPrivateReading r = GeodesicPrivateRead(TriMeshView{ p.data(), nv, tri.data(), nf },
    rec,
    GeodesicStripAssignment(this->Key, nbits),
    o,
    this->MaxSourceOffsetPercent / 100 * rec.reference.diagonal,
    SourceSearchOptions{ this->SourceSearch });
  this->RegionsRead = static_cast<int>(r.regions_read);
  if (r.regions_read == 0)
    vtkWarningMacro(<< "no recorded source lies on the suspect's surface (cropped away, or "
                       "another model): every bit reads 0");
  ExtractOutput out;
  out.soft = r.soft;
  out.vertex_bin = r.strip_of;
  out.region_array = names::StripId;
  std::vector<double> region(r.region_of.begin(), r.region_of.end());
  out.extra_arrays.push_back({ names::GeodesicRegion, std::move(region) });
  return out;
}
