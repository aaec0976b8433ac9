// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkGeodesicPrivateEmbed.h"

#include "method_domains.h"

#include "mesh/array_names.h"
#include "smp_parallel.h"

#include "formats/safe_output.h"
#include "geodesic_private.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkGeodesicPrivateEmbed);

bool vtkGeodesicPrivateEmbed::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Embed,
           { { "Regions", static_cast<double>(this->Regions) },
             { "Trim", static_cast<double>(this->Trim) },
             { "MaxPasses", static_cast<double>(this->MaxPasses) } });
}

vtkGeodesicPrivateEmbed::vtkGeodesicPrivateEmbed()
{
  this->FollowDefaultStrength(nullptr);
}
vtkGeodesicPrivateEmbed::~vtkGeodesicPrivateEmbed() = default;

void vtkGeodesicPrivateEmbed::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Regions: " << this->Regions << "\n";
  os << indent << "Trim: " << this->Trim << "\n";
  os << indent << "MaxPasses: " << this->MaxPasses << "\n";
}

vtkMeshMarkEmbedFilter::EmbedOutput vtkGeodesicPrivateEmbed::EmbedBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  const std::vector<unsigned char>& bits)
{
  using namespace meshmark;
  this->ForgetRecord();
  GeodesicOptions o;
  o.statistic = HistogramStatistic::Variance;
  o.strength = this->StrengthUsed;
  o.trim = this->Trim;
  o.max_passes = this->MaxPasses;
  o.parallel = SMPConcurrent();
  const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
  const TriMeshView view{ xyz.data(), nv, tri.data(), nf };
  GeodesicPrivateEmbedResult r = GeodesicPrivateEmbed(view,
    bits,
    GeodesicStripAssignment(this->Key, bits.size()),
    o,
    static_cast<std::size_t>(this->Regions));
  if (r.strips_unreached > 0)
    vtkWarningMacro(<< r.strips_unreached << " of " << bits.size() * r.record.sources.size()
                    << " strips (over " << r.record.sources.size()
                    << " regions) do not carry their bit; " << r.bits_unreached
                    << " bits do not in the regions' mean");
  // The registration reference from the marked mesh (the copy handed out,
  // in the original's pose): an unattacked copy registers exactly.
  r.record.reference = MakeRegistrationReference(TriMeshView{ r.xyz.data(), nv, tri.data(), nf });
  this->KeepRecord(WriteGeodesicRecord(r.record, this->Key));
  EmbedOutput out;
  out.xyz = std::move(r.xyz);
  out.unreached_bits = static_cast<int>(r.bits_unreached);
  out.vertex_bin = std::move(r.strip_of);
  out.region_array = names::StripId;
  std::vector<double> region(r.region_of.begin(), r.region_of.end());
  out.extra_arrays.push_back({ names::GeodesicRegion, std::move(region) });
  return out;
}
