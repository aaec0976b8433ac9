// SPDX-License-Identifier: GPL-3.0-or-later
#include "method_description.h"

#include "cho_vertex_norm.h"
#include "geodesic_private.h"
#include "geodesic_watermark.h"
#include "normal_bins_watermark.h"
#include "surface_private.h"

#include <stdexcept>

namespace meshmark
{
namespace
{
// A choice whose property takes the text (SetOptimiser(const char*)).
ParamDescription TextChoice(ParamDescription p)
{
  p.choice_as_text = true;
  return p;
}

// The owner's record of a private method: written by the embedding, read
// by the extraction.
MethodParam RecordParam()
{
  return {
    FileParam("record",
      "RecordFile",
      true,
      "the owner's record: written by the embedding, read by the extraction (never the key)"),
    ParamUse::Both,
    true
  };
}

MethodDescription Cho(int variant)
{
  MethodDescription m;
  m.name = variant == 0 ? "cho-mean" : "cho-var";
  m.title = variant == 0 ? "Cho et al. 2007, method I: vertex-norm histogram bin means"
                         : "Cho et al. 2007, method II: vertex-norm histogram bin variances";
  m.reference = "J.-W. Cho, R. Prost, H.-Y. Jung, An oblivious watermarking for 3-D polygonal "
                "meshes using distribution of vertex norms, IEEE TSP 55(1), 2007";
  m.blind = true;
  m.strength_meaning = "the paper's alpha: the shift of each bin's statistic";
  m.default_strength = variant == 0 ? kChoMeanDefaultStrength : kChoVarianceDefaultStrength;
  m.max_strength = kChoMaxStrength;
  m.calibration_ceiling = kChoCalibrationCeiling;
  m.embed_class = "vtkChoEmbed";
  m.extract_class = "vtkChoExtract";
  m.variant = variant;
  m.params = {
    { BooleanParam("area_weighted",
        "AreaWeighted",
        "surface centre of mass and area-weighted bin statistics (resampling disturbs them less)"),
      ParamUse::Both },
    { IntegerParam(
        "max_passes", "MaxPasses", 4, 1, 20, "re-embedding passes while the centre of mass drifts"),
      ParamUse::Embed },
  };
  return m;
}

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

MethodDescription NormalBins()
{
  MethodDescription m;
  m.name = "normal-bins";
  m.title = "Benedens 1999: centres of mass of bins of surface normals (private)";
  m.reference = "O. Benedens, Geometry-based watermarking of 3D models, IEEE CG&A 19(1), 1999";
  m.blind = false;
  m.strength_meaning = "Delta_max: the largest shift of a bin's normals, in bin radii";
  m.default_strength = kNormalBinDefaultDeltaMax;
  m.max_strength = kNormalBinMaxDeltaMax;
  m.calibration_ceiling = kNormalBinCalibrationCeiling;
  m.embed_class = "vtkNormalBinEmbed";
  m.extract_class = "vtkNormalBinExtract";
  m.params = {
    RecordParam(),
    { FileParam("avoid_record",
        "AvoidRecordFile",
        false,
        "another mark's record: bins overlapping its bins carry no bit"),
      ParamUse::Embed },
    { ChoiceParam("centres",
        "Centres",
        { "icosahedron", "spread", "key" },
        "spread",
        "bin centres: a subdivided icosahedron, n evenly spread, or drawn from the key"),
      ParamUse::Embed },
    { IntegerParam("bins", "NumberOfBins", 100, 1, 10000, "candidate bins n (spread, key)"),
      ParamUse::Embed },
    { IntegerParam("level", "Level", 2, 0, 5, "icosahedron subdivisions (2: 162 bins)"),
      ParamUse::Embed },
    { NumberParam("radius",
        "RadiusDegrees",
        10,
        0.01,
        90,
        "bin radius in degrees (capped at half the angle to the nearest centre)"),
      ParamUse::Embed },
    { NumberParam("alpha",
        "AlphaDegrees",
        5,
        0,
        90,
        "largest turn of a normal outside the marked bins, degrees (at Delta_max 0.3)"),
      ParamUse::Embed },
    { NumberParam("beta",
        "BetaDegrees",
        10,
        0,
        90,
        "largest turn of a normal in a marked bin, degrees (at Delta_max 0.3)"),
      ParamUse::Embed },
    { NumberParam("w1", "W1", 0.4, 0, 1, "weight of the radius term of the cost; w2 = 1 - w1"),
      ParamUse::Embed },
    { IntegerParam("iterations", "Iterations", 3, 1, 100, "passes over the vertices"),
      ParamUse::Embed },
    { IntegerParam("refinements", "Refinements", 2, 1, 100, "searches per vertex and pass"),
      ParamUse::Embed },
    { NumberParam("search_range",
        "SearchRange",
        0.1,
        1e-6,
        10,
        "search box half-width delta, in mean edge lengths (at Delta_max 0.3)"),
      ParamUse::Embed },
    { BooleanParam("reduce_range", "ReduceRange", "halve delta after each pass"), ParamUse::Embed },
    { TextChoice(ChoiceParam("optimiser",
        "Optimiser",
        { "neldermead", "sbplx", "cobyla", "bobyqa", "praxis" },
        "neldermead",
        "nlopt's derivative-free algorithm")),
      ParamUse::Embed },
    { IntegerParam(
        "max_evaluations", "MaxEvaluations", 40, 4, 10000, "cost evaluations per search"),
      ParamUse::Embed },
    { BooleanParam("mean_cost",
        "MeanCost",
        "a position's cost is the mean over the vertex's faces, not the paper's maximum"),
      ParamUse::Embed },
    { BooleanParam(
        "area_weighted", "AreaWeighted", "area-weighted centres of mass (kept in the record)"),
      ParamUse::Embed },
    { BooleanParam("equal_regions",
        "EqualRegions",
        "turn each bin so that its centre of mass lies on the y axis (equal 0 and 1 regions)"),
      ParamUse::Embed },
    { BooleanParam("stable_bins",
        "PreferStableBins",
        "only bins likely to survive carry bits (enough faces, away from the border, smooth)"),
      ParamUse::Embed },
    { NumberParam("max_residual",
        "MaxResidualPercent",
        1,
        0,
        100,
        "largest registration residual (RMS, % of the diagonal) of a copy still read; 100 reads "
        "any copy, whatever share of the reference points lies on its surface"),
      ParamUse::Extract },
    { NumberParam("min_inliers",
        "MinInliers",
        0.5,
        0,
        1,
        "smallest share of the record's points that must find the suspect's surface"),
      ParamUse::Extract },
    { BooleanParam("skip_registration",
        "SkipRegistration",
        "the suspect is in the original's pose: no registration"),
      ParamUse::Extract },
  };
  return m;
}

MethodDescription SurfacePrivate()
{
  MethodDescription m;
  m.name = "surface-private";
  m.title = "MeshMark: key-signed smooth bumps of the surface in R patches per bit, read against "
            "the owner's samples of the original (private)";
  m.reference = "after E. Praun, H. Hoppe, A. Finkelstein, Robust mesh watermarking, SIGGRAPH "
                "1999; the patches, weights and reading are MeshMark's";
  m.blind = false;
  m.strength_meaning = "the bumps' peak height along the normal, in % of the bounding-box diagonal";
  m.default_strength = kSurfacePrivateDefaultStrength;
  m.max_strength = kSurfacePrivateMaxStrength;
  m.calibration_ceiling = kSurfacePrivateCalibrationCeiling;
  m.embed_class = "vtkSurfacePrivateEmbed";
  m.extract_class = "vtkSurfacePrivateExtract";
  m.params = {
    RecordParam(),
    { IntegerParam("replicas",
        "Replicas",
        3,
        1,
        64,
        "patches per bit, spread over the surface (a crop removes some, not all); on a mesh too "
        "small for patches of 32 vertices, as layers of N patches over one another"),
      ParamUse::Embed },
    { IntegerParam("samples",
        "Samples",
        256,
        4,
        100000,
        "samples of the original kept per patch in the record (at most)"),
      ParamUse::Embed },
    { NumberParam("max_offset",
        "MaxOffsetPercent",
        1,
        0,
        100,
        "the farthest crossing of a sample's normal line with the suspect that is read (% of the "
        "diagonal)"),
      ParamUse::Extract },
  };
  return m;
}

std::vector<MethodDescription> MakeMethods()
{
  return { Cho(0),
    Cho(1),
    Geodesic(0),
    Geodesic(1),
    Geodesic(2),
    GeodesicPrivate(),
    NormalBins(),
    SurfacePrivate() };
}
} // namespace

ParamDescription MethodDescription::StrengthParam(ParamUse use) const
{
  ParamDescription p = NumberParam("strength",
    "Strength",
    default_strength,
    0,
    max_strength,
    use == ParamUse::Extract ? "the strength used at embedding: it scales the soft values only"
                             : "");
  if (use != ParamUse::Extract)
    p.help = "strength: " + strength_meaning;
  p.min_open = true;
  if (!blind && use == ParamUse::Extract)
  {
    p.default_value = "0"; // the record's
    p.min_open = false;
    p.help += " (0: the record's)";
  }
  return p;
}

std::vector<ParamDescription> CommonStageParams(ParamUse use)
{
  ParamDescription key;
  key.name = "key";
  key.type = ParamType::Secret;
  key.property = "KeyBytes";
  key.required = true;
  key.help = "the secret key's bytes (from C++ or the command; else key_file, else MESHMARK_KEY)";
  std::vector<ParamDescription> v{ key,
    FileParam("key_file",
      "KeyFile",
      false,
      "a file whose bytes are the key (one trailing newline stripped); the key, if given, comes "
      "first, MESHMARK_KEY last") };
  if (use == ParamUse::Embed)
  {
    ParamDescription payload;
    payload.name = "payload";
    payload.type = ParamType::String;
    payload.property = "PayloadHex";
    payload.required = true;
    payload.help = "the payload in hex, most significant bit of the first digit first";
    v.push_back(payload);
  }
  v.push_back(IntegerParam("bits", "NumberOfBits", 64, 1, 4096, "number of raw embedded bits N"));
  v.push_back(BooleanParam("ecc",
    "ErrorCorrection",
    use == ParamUse::Embed
      ? "error correction: CRC-16 + rate-1/2 convolutional code (the payload has N/2 - 22 bits)"
      : "decode the error-correcting layer (as at embedding)"));
  if (use == ParamUse::Extract)
    v.push_back(StringParam("expected_payload",
      "ExpectedPayloadHex",
      "",
      "the payload (hex) that was embedded: the run also reports the BER"));
  if (use == ParamUse::Extract)
  {
    ParamDescription fa = NumberParam("false_alarm",
      "FalseAlarm",
      1e-6,
      0,
      0.5,
      "false-alarm probability of the detection decision: detected when p_value <= it");
    fa.min_open = true;
    v.push_back(fa);
  }
  if (use == ParamUse::Embed)
    v.push_back(BooleanParam(
      "diagnostics", "Diagnostics", "fill output port 1 with diagnostic arrays (never the key)"));
  return v;
}

std::vector<ParamDescription> MethodDescription::StageParams(ParamUse use) const
{
  std::vector<ParamDescription> v = CommonStageParams(use);
  if (!blind && use == ParamUse::Extract)
    for (auto& p : v)
      if (p.name == "bits")
      {
        p.default_value = "0"; // the record's
        p.min = 0;
        p.help += " (0: the record's)";
      }
  v.push_back(StrengthParam(use));
  for (const auto& p : params)
    if (p.use == ParamUse::Both || p.use == use)
    {
      v.push_back(p.param);
      v.back().written = use == ParamUse::Embed && p.written_by_embed;
    }
  return v;
}

const MethodParam* MethodDescription::FindParam(const std::string& n) const
{
  for (const auto& p : params)
    if (p.param.name == n)
      return &p;
  return nullptr;
}

double MethodDescription::ResolveStrength(double strength) const
{
  if (strength == 0)
    return default_strength;
  return StrengthParam(ParamUse::Embed).CheckNumber(strength);
}

const std::vector<MethodDescription>& Methods()
{
  static const std::vector<MethodDescription> methods = MakeMethods();
  return methods;
}

const MethodDescription* FindMethod(const std::string& name)
{
  for (const auto& m : Methods())
    if (m.name == name)
      return &m;
  return nullptr;
}

std::string MethodNames()
{
  std::string s;
  for (const auto& m : Methods())
    s += (s.empty() ? "" : ", ") + m.name;
  return s;
}

const MethodDescription& GetMethod(const std::string& name)
{
  if (const MethodDescription* m = FindMethod(name))
    return *m;
  throw std::invalid_argument("unknown method '" + name + "' (known: " + MethodNames() + ")");
}
} // namespace meshmark
