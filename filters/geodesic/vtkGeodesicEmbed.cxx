// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkGeodesicEmbed.h"

#include "geodesic_params.h"
#include "method_domains.h"

#include "mesh/array_names.h"

#include "geodesic_source.h"
#include "geodesic_watermark.h"
#include "geometry/volume_moments.h"
#include "smp_parallel.h"

#include "vtkObjectFactory.h"

#include <string>

vtkStandardNewMacro(vtkGeodesicEmbed);

bool vtkGeodesicEmbed::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Embed,
           { { "Trim", static_cast<double>(this->Trim) },
             { "MaxPasses", static_cast<double>(this->MaxPasses) } }) &&
         meshmark::CheckDomains(this,
           meshmark::geodesic_params::MomentDomain(),
           { { "Domain", static_cast<double>(this->Domain) } });
}

vtkGeodesicEmbed::vtkGeodesicEmbed()
{
  this->FollowDefaultStrength(nullptr);
}

void vtkGeodesicEmbed::SetVariant(int variant)
{
  this->ChangeVariant(this->Variant, variant, ROBUST);
}
vtkGeodesicEmbed::~vtkGeodesicEmbed() = default;

const char* vtkGeodesicEmbed::GetMethodName()
{
  return this->Variant == MEAN ? "geodesic-mean"
                               : (this->Variant == ROBUST ? "geodesic-robust" : "geodesic-var");
}

void vtkGeodesicEmbed::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Variant: " << this->GetMethodName() << "\n";
  os << indent << "Trim: " << this->Trim << "\n";
  os << indent << "MaxPasses: " << this->MaxPasses << "\n";
  os << indent << "Domain: " << this->Domain << "\n";
  os << indent << "EqualAreaStrips: " << this->EqualAreaStrips << "\n";
}

vtkMeshMarkEmbedFilter::EmbedOutput vtkGeodesicEmbed::EmbedBits(const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  const std::vector<unsigned char>& bits)
{
  meshmark::GeodesicOptions o;
  o.statistic = this->Variant == MEAN ? meshmark::HistogramStatistic::Mean
                                      : meshmark::HistogramStatistic::Variance;
  o.strength = this->StrengthUsed;
  o.trim = this->Trim;
  o.equal_area = this->EqualAreaStrips;
  o.max_passes = this->MaxPasses;
  o.parallel = meshmark::SMPConcurrent();
  const std::size_t n = xyz.size() / 3, nf = tri.size() / 3;
  const meshmark::TriMeshView view{ xyz.data(), n, tri.data(), nf };
  const auto domain = static_cast<meshmark::MomentDomain>(this->Domain);
  // The triangles never change: their topology is analysed once.
  const meshmark::MomentTopology topology = meshmark::AnalyseMomentTopology(view);
  const meshmark::MomentFrame frame = meshmark::ComputeMomentFrame(view, domain, &topology);
  if (!frame.closed)
    vtkWarningMacro(<< "the mesh is not closed: " << frame.closing_faces
                    << " cone triangles close its holes for the moments; cropping or filling "
                       "those holes would move the source");
  if (const std::string w = meshmark::SymmetryWarning(frame); !w.empty())
    vtkWarningMacro(<< w);
  const std::string key = this->Key;
  auto finder = [&](const std::vector<double>& p)
  {
    const meshmark::TriMeshView v{ p.data(), n, tri.data(), nf };
    return meshmark::FindGeodesicSource(v, meshmark::ComputeMomentFrame(v, domain, &topology), key)
      .source;
  };
  meshmark::GeodesicEmbedResult r = meshmark::GeodesicEmbed(
    view, bits, meshmark::GeodesicStripAssignment(key, bits.size()), o, finder);
  if (r.vertices_unreachable > 0)
    vtkWarningMacro(<< r.vertices_unreachable << " of " << n
                    << " vertices lie on connected components the front from the source never "
                       "reaches: they carry no mark");
  if (r.strips_unreached > 0)
    vtkWarningMacro(<< r.strips_unreached << " of " << bits.size()
                    << " strips do not carry their bit after " << r.passes
                    << " passes (too few vertices, or moves bounded by the mesh)");
  EmbedOutput out;
  out.xyz = std::move(r.xyz);
  out.vertex_bin = std::move(r.strip_of);
  out.unreached_bits = static_cast<int>(r.strips_unreached);
  out.region_array = meshmark::names::StripId;
  out.extra_arrays.push_back({ meshmark::names::GeodesicDistance, std::move(r.distance) });
  return out;
}
