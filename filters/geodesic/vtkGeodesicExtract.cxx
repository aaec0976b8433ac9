// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkGeodesicExtract.h"

#include "geodesic_params.h"
#include "method_domains.h"

#include "mesh/array_names.h"

#include "geodesic_source.h"
#include "geodesic_sync.h"
#include "geodesic_watermark.h"
#include "geometry/fast_marching.h"
#include "geometry/triangle_bvh.h"
#include "geometry/volume_moments.h"

#include "vtkObjectFactory.h"

#include <string>

#include <algorithm>
#include <cmath>
#include <utility>

vtkStandardNewMacro(vtkGeodesicExtract);

bool vtkGeodesicExtract::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Extract,
           { { "Trim", static_cast<double>(this->Trim) },
             { "SignMargin", static_cast<double>(this->SignMargin) },
             { "SourceSearch", static_cast<double>(this->SourceSearch) } }) &&
         meshmark::CheckDomains(this,
           meshmark::geodesic_params::MomentDomain(),
           { { "Domain", static_cast<double>(this->Domain) } });
}

vtkGeodesicExtract::vtkGeodesicExtract()
{
  this->FollowDefaultStrength(nullptr);
}

namespace
{
// The source search a variant reads with unless told otherwise: the
// papers' methods read from the source found, the robust one refines it.
int DefaultSourceSearch(int variant)
{
  return variant == vtkGeodesicExtract::ROBUST ? 16 : 0;
}
}

void vtkGeodesicExtract::SetVariant(int variant)
{
  const int before = this->Variant;
  this->ChangeVariant(this->Variant, variant, ROBUST);
  if (this->SourceSearch == DefaultSourceSearch(before))
    this->SourceSearch = DefaultSourceSearch(this->Variant);
}
vtkGeodesicExtract::~vtkGeodesicExtract() = default;

const char* vtkGeodesicExtract::GetMethodName()
{
  return this->Variant == 0 ? "geodesic-mean"
                            : (this->Variant == ROBUST ? "geodesic-robust" : "geodesic-var");
}

void vtkGeodesicExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Variant: " << this->GetMethodName() << "\n";
  os << indent << "Trim: " << this->Trim << "\n";
  os << indent << "Domain: " << this->Domain << "\n";
  os << indent << "EqualAreaStrips: " << this->EqualAreaStrips << "\n";
  os << indent << "SignMargin: " << this->SignMargin << "\n";
  os << indent << "SourceSearch: " << this->SourceSearch << "\n";
}

vtkMeshMarkExtractFilter::ExtractOutput vtkGeodesicExtract::ExtractBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  std::size_t nbits)
{
  meshmark::GeodesicOptions o;
  o.statistic = this->Variant == 0 ? meshmark::HistogramStatistic::Mean
                                   : meshmark::HistogramStatistic::Variance;
  o.strength = this->StrengthUsed;
  o.trim = this->Trim;
  o.equal_area = this->EqualAreaStrips;
  const meshmark::TriMeshView view{ xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3 };
  const meshmark::MomentFrame frame =
    meshmark::ComputeMomentFrame(view, static_cast<meshmark::MomentDomain>(this->Domain));
  if (const std::string w = meshmark::SymmetryWarning(frame); !w.empty())
    vtkWarningMacro(<< w);
  std::vector<std::pair<bool, bool>> signs{ { false, false } };
  const bool weak1 = std::fabs(frame.skewness[0]) < this->SignMargin;
  const bool weak2 = std::fabs(frame.skewness[1]) < this->SignMargin;
  if (weak1)
    signs.push_back({ true, false });
  if (weak2)
    signs.push_back({ false, true });
  if (weak1 && weak2)
    signs.push_back({ true, true });
  const auto assignment = meshmark::GeodesicStripAssignment(this->Key, nbits);
  // Every hypothesis is read, then scored by the mean of min(|soft| / c, 1)
  // with c the median |soft| over all hypotheses together: the right frame
  // has most strips near the mark's strength, a wrong one scattered natural
  // values, mostly below it. Dividing by c makes the choice independent of
  // the Strength given here (a clip at |soft| = 1 was not: man.off, ProMean
  // embedded at 0.036 and read at the default 0.1, picked the wrong sign of
  // e2, BER 0.44-0.52), and unlike a pure concentration score (mean / rms
  // of |soft|) it keeps choosing right when an attack scatters the mark
  // (bunny00 ProVar after noise 0.5 %: 0.02 against 0.11).
  std::vector<meshmark::GeodesicExtractResult> reads;
  std::vector<meshmark::SurfacePoint> sources;
  std::vector<double> pooled;
  meshmark::FastMarching marching(view, o.unfold_obtuse); // set up once for every hypothesis
  for (const auto& [f1, f2] : signs)
  {
    const auto src = meshmark::FindGeodesicSource(view, frame.WithSigns(f1, f2), this->Key).source;
    sources.push_back(src);
    reads.push_back(meshmark::GeodesicExtract(marching, view, src, assignment, o));
    for (double v : reads.back().soft)
      pooled.push_back(std::fabs(v));
  }
  std::nth_element(
    pooled.begin(), pooled.begin() + static_cast<std::ptrdiff_t>(pooled.size() / 2), pooled.end());
  const double scale = pooled.empty() ? 0 : pooled[pooled.size() / 2];
  auto confidence = [scale](const std::vector<double>& soft)
  {
    double c = 0;
    for (double v : soft)
      c += scale > 0 ? std::min(std::fabs(v) / scale, 1.0) : 0.0;
    return c;
  };
  std::size_t chosen = 0;
  double bestConfidence = -1;
  for (std::size_t h = 0; h < reads.size(); ++h)
  {
    const double c = confidence(reads[h].soft);
    if (c > bestConfidence)
    {
      bestConfidence = c;
      chosen = h;
    }
  }
  // The chosen frame's source refined by the same confidence (magnitudes
  // only: see geodesic_sync.h).
  this->SourceReads = this->SourceMoves = 0;
  if (this->SourceSearch > 0)
  {
    const meshmark::TriangleBvh bvh(view);
    meshmark::SourceSearchOptions so;
    so.max_reads = this->SourceSearch;
    meshmark::RefinedReading r = meshmark::RefineGeodesicSource(marching,
      view,
      bvh,
      sources[chosen],
      std::move(reads[chosen]),
      assignment,
      o,
      confidence,
      so);
    reads[chosen] = std::move(r.reading);
    this->SourceReads = r.reads;
    this->SourceMoves = r.moves;
  }
  ExtractOutput best;
  best.soft = std::move(reads[chosen].soft);
  for (std::size_t h = 0; h < reads.size(); ++h)
    if (h != chosen)
      best.alternatives.push_back(std::move(reads[h].soft));
  best.vertex_bin = std::move(reads[chosen].strip_of);
  best.extra_arrays.push_back(
    { meshmark::names::GeodesicDistance, std::move(reads[chosen].distance) });
  this->SignHypotheses = static_cast<int>(signs.size());
  best.region_array = meshmark::names::StripId;
  return best;
}
