// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkGeodesicExtract.h"

#include "MeshMarkGeodesicSource.h"
#include "geodesic_watermark.h"
#include "volume_moments.h"

#include "vtkObjectFactory.h"

#include <algorithm>
#include <cmath>
#include <utility>

vtkStandardNewMacro(vtkGeodesicExtract);

vtkGeodesicExtract::vtkGeodesicExtract() = default;
vtkGeodesicExtract::~vtkGeodesicExtract() = default;

const char* vtkGeodesicExtract::GetMethodName()
{
  return this->Variant == 0 ? "geodesic-mean" : "geodesic-var";
}

void vtkGeodesicExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Variant: " << (this->Variant == 0 ? "Mean" : "Variance") << "\n";
  os << indent << "Trim: " << this->Trim << "\n";
  os << indent << "Domain: " << this->Domain << "\n";
  os << indent << "EqualAreaStrips: " << this->EqualAreaStrips << "\n";
  os << indent << "SignMargin: " << this->SignMargin << "\n";
}

vtkMeshMarkExtractFilter::ExtractOutput vtkGeodesicExtract::ExtractBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  std::size_t nbits)
{
  meshmark::GeodesicOptions o;
  o.statistic = this->Variant == 0 ? meshmark::HistogramStatistic::Mean
                                   : meshmark::HistogramStatistic::Variance;
  o.strength = this->Strength > 0 ? this->Strength : (this->Variant == 0 ? 0.1 : 0.2);
  o.trim = this->Trim;
  o.equal_area = this->EqualAreaStrips;
  const meshmark::TriMeshView view{ xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3 };
  const meshmark::MomentFrame frame =
    meshmark::ComputeMomentFrame(view, static_cast<meshmark::MomentDomain>(this->Domain));
  if (const std::string w = meshmark::SymmetryWarning(meshmark::SymmetryAxis(frame)); !w.empty())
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
  ExtractOutput best;
  double bestConfidence = -1;
  for (const auto& [f1, f2] : signs)
  {
    const auto src = meshmark::FindGeodesicSource(view, frame.WithSigns(f1, f2), this->Key).source;
    meshmark::GeodesicExtractResult r = meshmark::GeodesicExtract(view, src, assignment, o);
    double confidence = 0;
    for (double s : r.soft)
      confidence += std::min(std::fabs(s), 1.0);
    confidence /= static_cast<double>(std::max<std::size_t>(1, r.soft.size()));
    if (confidence > bestConfidence)
    {
      bestConfidence = confidence;
      best.soft = std::move(r.soft);
      best.vertex_bin = std::move(r.strip_of);
      best.extra_arrays.clear();
      best.extra_arrays.push_back({ "GeodesicDistance", std::move(r.distance) });
    }
  }
  this->SignHypotheses = static_cast<int>(signs.size());
  best.region_array = "StripId";
  return best;
}
