// SPDX-License-Identifier: GPL-3.0-or-later
#include "geodesic_description.h"

#include "geodesic_private.h"
#include "geodesic_watermark.h"

namespace meshmark
{
namespace
{
MethodDescription Geodesic(int variant)
{
  MethodDescription m;
  const bool robust = variant == 2;
  m.name = variant == 0 ? "geodesic-mean" : (robust ? "geodesic-robust" : "geodesic-var");
  m.title = variant == 0 ? "Luo & Bors 2011, ProMean: geodesic-distance histogram strip means"
            : robust
              ? "MeshMark: ProVar's strips at the distortion budget, the source refined at reading"
              : "Luo & Bors 2011, ProVar: geodesic-distance histogram strip variances";
  m.reference = "M. Luo, A. G. Bors, Surface-preserving robust watermarking of 3-D shapes, "
                "IEEE TIP 20(10), 2011";
  m.blind = true;
  m.strength_meaning = variant == 0 ? "alpha: the strip mean is 1/2 +- alpha"
                                    : "alpha: the strip's second moment is 1/3 +- alpha/3";
  m.default_strength = variant == 0 ? kProMeanDefaultStrength
                       : robust     ? kRobustGeodesicDefaultStrength
                                    : kProVarDefaultStrength;
  m.max_strength = variant == 0 ? kProMeanMaxStrength : kProVarMaxStrength;
  m.calibration_ceiling = variant == 0 ? kProMeanCalibrationCeiling : kProVarCalibrationCeiling;
  m.embed_class = "vtkGeodesicEmbed";
  m.extract_class = "vtkGeodesicExtract";
  m.variant = variant;
  m.params = {
    { NumberParam("trim",
        "Trim",
        0.01,
        0,
        0.4,
        "fraction of the surface area ignored at each end of the distance range"),
      ParamUse::Both },
    { BooleanParam(
        "equal_area", "EqualAreaStrips", "strips of equal area instead of equal geodesic width"),
      ParamUse::Both },
    { IntegerParam("max_passes", "MaxPasses", 4, 1, 20, "embed-and-verify passes"),
      ParamUse::Embed },
    { NumberParam("sign_margin",
        "SignMargin",
        0.05,
        0,
        10,
        "|skewness| of an axis below which both of its signs are tried"),
      ParamUse::Extract },
  };
  if (robust)
    m.params.push_back({ IntegerParam("source_search",
                           "SourceSearch",
                           16,
                           0,
                           1000,
                           "readings a compass search of the source may add (0: read from the "
                           "source found)"),
      ParamUse::Extract });
  return m;
}

MethodDescription GeodesicPrivate()
{
  MethodDescription m;
  m.name = "geodesic-private";
  m.title = "MeshMark: ProVar's strips in K regions, read with the owner's record (private)";
  m.reference = "after M. Luo, A. G. Bors, IEEE TIP 20(10), 2011; the record and regions are "
                "MeshMark's";
  m.blind = false;
  m.strength_meaning = "alpha: the strip's second moment is 1/3 +- alpha/3";
  m.default_strength = kPrivateGeodesicDefaultStrength;
  m.max_strength = kProVarMaxStrength;
  m.calibration_ceiling = kProVarCalibrationCeiling;
  m.embed_class = "vtkGeodesicPrivateEmbed";
  m.extract_class = "vtkGeodesicPrivateExtract";
  m.params = {
    RecordParam(),
    { IntegerParam("regions",
        "Regions",
        2,
        1,
        16,
        "regions of the surface, each with its own source and the whole payload"),
      ParamUse::Embed },
    { NumberParam("trim",
        "Trim",
        0.01,
        0,
        0.4,
        "fraction of a region's area ignored at each end of its distance range"),
      ParamUse::Embed },
    { IntegerParam("max_passes", "MaxPasses", 4, 1, 20, "embed-and-verify passes per region"),
      ParamUse::Embed },
    { NumberParam("max_source_offset",
        "MaxSourceOffsetPercent",
        1,
        0,
        100,
        "a recorded source farther than this from the registered copy's surface (% of the "
        "diagonal) was cropped away"),
      ParamUse::Extract },
    { IntegerParam("source_search",
        "SourceSearch",
        0,
        0,
        1000,
        "readings a compass search of each source may add (0: the recorded source)"),
      ParamUse::Extract },
  };
  return m;
}

} // namespace

void method_list::geodesic(std::vector<MethodDescription>& methods)
{
  methods.push_back(Geodesic(0));
  methods.push_back(Geodesic(1));
  methods.push_back(Geodesic(2));
  methods.push_back(GeodesicPrivate());
}
} // namespace meshmark
