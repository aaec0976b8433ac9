// SPDX-License-Identifier: GPL-3.0-or-later
#include "normal_bins_description.h"

#include "normal_bins_watermark.h"

namespace meshmark
{
namespace
{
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
  m.embed_class = "vtkNormalBinsEmbed";
  m.extract_class = "vtkNormalBinsExtract";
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

} // namespace

void method_list::normal_bins(std::vector<MethodDescription>& methods)
{
  methods.push_back(NormalBins());
}
} // namespace meshmark
