// SPDX-License-Identifier: GPL-3.0-or-later
#include "pipeline.h"

#include "normal_bin_watermark.h"
#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkCallbackCommand.h"
#include "vtkChoEmbed.h"
#include "vtkChoExtract.h"
#include "vtkClusterAttack.h"
#include "vtkCropAttack.h"
#include "vtkFastMarchingGeodesic.h"
#include "vtkGeodesicEmbed.h"
#include "vtkGeodesicExtract.h"
#include "vtkGeodesicStrips.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshMarkWriter.h"
#include "vtkMeshSanitize.h"
#include "vtkMomentAlignment.h"
#include "vtkNew.h"
#include "vtkNoiseAttack.h"
#include "vtkNormalBinEmbed.h"
#include "vtkNormalBinExtract.h"
#include "vtkNormalBinning.h"
#include "vtkNormalConsistency.h"
#include "vtkQuantizeAttack.h"
#include "vtkRemeshAttack.h"
#include "vtkReorderAttack.h"
#include "vtkSimilarityAttack.h"
#include "vtkSimplifyAttack.h"
#include "vtkSincSmoothAttack.h"
#include "vtkSmartPointer.h"
#include "vtkSmoothAttack.h"
#include "vtkSubdivideAttack.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <set>
#include <unistd.h>

namespace meshmark
{
namespace
{
using Setter = std::function<void(vtkAlgorithm*, const std::string&)>;

struct Param
{
  ParamInfo info;
  Setter set;
};

struct StageDef
{
  StageInfo info;
  std::function<vtkSmartPointer<vtkAlgorithm>()> make;
  std::map<std::string, Param> params;
  RunError::Kind failure = RunError::Processing;
};

[[noreturn]] void BadValue(const std::string& value, const char* what)
{
  throw std::invalid_argument("'" + value + "' is not " + what);
}

double ToNumber(const std::string& v)
{
  std::size_t used = 0;
  double d;
  try
  {
    d = std::stod(v, &used);
  }
  catch (...)
  {
    BadValue(v, "a number");
  }
  if (used != v.size() || !std::isfinite(d))
    BadValue(v, "a finite number");
  return d;
}

long long ToInteger(const std::string& v)
{
  std::size_t used = 0;
  long long i;
  try
  {
    i = std::stoll(v, &used);
  }
  catch (...)
  {
    BadValue(v, "an integer");
  }
  if (used != v.size())
    BadValue(v, "an integer");
  return i;
}

bool ToBool(const std::string& v)
{
  if (v == "true" || v == "1" || v == "yes" || v == "on")
    return true;
  if (v == "false" || v == "0" || v == "no" || v == "off" || v.empty())
    return false;
  BadValue(v, "a boolean (true/false)");
}

template<typename T>
T* As(vtkAlgorithm* a)
{
  return static_cast<T*>(a);
}

// Registry helpers: typed parameters bound to a filter's setter.
template<typename T>
Param NumberParam(const char* name, const char* help, void (T::*set)(double))
{
  return { { name, "number", help },
    [set](vtkAlgorithm* a, const std::string& v) { (As<T>(a)->*set)(ToNumber(v)); } };
}
template<typename T>
Param IntParam(const char* name, const char* help, void (T::*set)(int))
{
  return { { name, "integer", help }, [set](vtkAlgorithm* a, const std::string& v) {
            (As<T>(a)->*set)(static_cast<int>(ToInteger(v)));
          } };
}
template<typename T>
Param SeedParam(void (T::*set)(vtkTypeUInt64))
{
  return { { "seed", "integer", "seed of the attack's randomness" },
    [set](vtkAlgorithm* a, const std::string& v)
    {
      const long long s = ToInteger(v);
      if (s < 0)
        BadValue(v, "a seed (a non-negative integer)");
      (As<T>(a)->*set)(static_cast<vtkTypeUInt64>(s));
    } };
}
template<typename T>
Param BoolParam(const char* name, const char* help, void (T::*set)(bool))
{
  return { { name, "boolean", help },
    [set](vtkAlgorithm* a, const std::string& v) { (As<T>(a)->*set)(ToBool(v)); } };
}

template<typename T>
void AddEmbedParams(StageDef& s)
{
  s.params["key"] = { { "key", "secret", "the secret key (bytes)" },
    [](vtkAlgorithm* a, const std::string& v) { As<T>(a)->SetKeyBytes(v); } };
  s.params["payload"] = { { "payload", "string", "payload in hex" },
    [](vtkAlgorithm* a, const std::string& v) { As<T>(a)->SetPayloadHex(v.c_str()); } };
  s.params["bits"] =
    IntParam<T>("bits", "number of raw embedded bits N (default 64)", &T::SetNumberOfBits);
  s.params["ecc"] =
    BoolParam<T>("ecc", "error correction: CRC-16 + convolutional code", &T::SetErrorCorrection);
  s.params["strength"] = NumberParam<T>("strength", "method strength", &T::SetStrength);
  s.params["diagnostics"] =
    BoolParam<T>("diagnostics", "fill output port 1 with diagnostic arrays", &T::SetDiagnostics);
}

template<typename T>
void AddExtractParams(StageDef& s)
{
  s.params["key"] = { { "key", "secret", "the secret key (bytes)" },
    [](vtkAlgorithm* a, const std::string& v) { As<T>(a)->SetKeyBytes(v); } };
  s.params["bits"] =
    IntParam<T>("bits", "number of raw embedded bits N (default 64)", &T::SetNumberOfBits);
  s.params["ecc"] =
    BoolParam<T>("ecc", "decode the error-correcting layer", &T::SetErrorCorrection);
  s.params["strength"] =
    NumberParam<T>("strength", "strength used at embedding (scales soft values)", &T::SetStrength);
}

std::map<std::string, StageDef> MakeRegistry()
{
  std::map<std::string, StageDef> r;
  {
    StageDef s;
    s.info = { "read",
      std::string("read a mesh file (") + vtkMeshMarkReader::SupportedExtensions() + ")",
      true,
      {} };
    s.make = [] { return vtkSmartPointer<vtkMeshMarkReader>::New(); };
    s.params["file"] = { { "file", "string", "file to read" },
      [](vtkAlgorithm* a, const std::string& v)
      { As<vtkMeshMarkReader>(a)->SetFileName(v.c_str()); } };
    s.failure = RunError::Input;
    r["read"] = s;
  }
  {
    StageDef s;
    s.info = { "write",
      std::string("write a mesh file atomically (") + vtkMeshMarkWriter::SupportedExtensions() +
        ")",
      false,
      {} };
    s.make = [] { return vtkSmartPointer<vtkMeshMarkWriter>::New(); };
    s.params["file"] = { { "file", "string", "file to write" },
      [](vtkAlgorithm* a, const std::string& v)
      { As<vtkMeshMarkWriter>(a)->SetFileName(v.c_str()); } };
    s.failure = RunError::Output;
    r["write"] = s;
  }
  {
    StageDef s;
    s.info = { "sanitize",
      "triangulate; drop degenerate and duplicate faces and unreferenced vertices",
      false,
      {} };
    s.make = [] { return vtkSmartPointer<vtkMeshSanitize>::New(); };
    s.params["merge_points"] = BoolParam<vtkMeshSanitize>("merge_points",
      "merge coincident vertices (default false)",
      &vtkMeshSanitize::SetMergePoints);
    s.params["merge_tolerance"] = NumberParam<vtkMeshSanitize>("merge_tolerance",
      "merge distance as a fraction of the bounding-box diagonal (default 0)",
      &vtkMeshSanitize::SetMergeTolerance);
    s.params["drop_duplicates"] = BoolParam<vtkMeshSanitize>("drop_duplicates",
      "drop duplicate faces (default true)",
      &vtkMeshSanitize::SetDropDuplicateFaces);
    s.failure = RunError::Input;
    r["sanitize"] = s;
  }
  for (int variant : { 0, 1 })
  {
    const std::string name = variant == 0 ? "cho-mean" : "cho-var";
    const std::string what = variant == 0 ? "method I, bin means" : "method II, bin variances";
    StageDef e;
    e.info = {
      name + "-embed", "Cho et al. 2007 vertex-norm histogram watermark (" + what + ")", false, {}
    };
    e.make = [variant]
    {
      auto f = vtkSmartPointer<vtkChoEmbed>::New();
      f->SetVariant(variant);
      return f;
    };
    AddEmbedParams<vtkChoEmbed>(e);
    e.params["area_weighted"] = BoolParam<vtkChoEmbed>("area_weighted",
      "surface centre and area-weighted statistics (default false)",
      &vtkChoEmbed::SetAreaWeighted);
    e.params["max_passes"] = IntParam<vtkChoEmbed>("max_passes",
      "re-embedding passes while the centre drifts (default 4)",
      &vtkChoEmbed::SetMaxPasses);
    r[e.info.type] = e;
    StageDef x;
    x.info = { name + "-extract", "blind extraction of the " + name + " watermark", false, {} };
    x.make = [variant]
    {
      auto f = vtkSmartPointer<vtkChoExtract>::New();
      f->SetVariant(variant);
      return f;
    };
    AddExtractParams<vtkChoExtract>(x);
    x.params["area_weighted"] = BoolParam<vtkChoExtract>(
      "area_weighted", "as at embedding (default false)", &vtkChoExtract::SetAreaWeighted);
    r[x.info.type] = x;
  }
  for (int variant : { 0, 1 })
  {
    const std::string name = variant == 0 ? "geodesic-mean" : "geodesic-var";
    const std::string what = variant == 0 ? "ProMean, strip means" : "ProVar, strip variances";
    StageDef e;
    e.info = { name + "-embed",
      "Luo & Bors 2011 geodesic-distance histogram watermark (" + what + ")",
      false,
      {} };
    e.make = [variant]
    {
      auto f = vtkSmartPointer<vtkGeodesicEmbed>::New();
      f->SetVariant(variant);
      return f;
    };
    AddEmbedParams<vtkGeodesicEmbed>(e);
    e.params["trim"] = NumberParam<vtkGeodesicEmbed>("trim",
      "fraction of the surface area ignored at each end of the distance range (default 0.01)",
      &vtkGeodesicEmbed::SetTrim);
    e.params["equal_area"] = BoolParam<vtkGeodesicEmbed>("equal_area",
      "strips of equal area instead of equal geodesic width (default false)",
      &vtkGeodesicEmbed::SetEqualAreaStrips);
    e.params["max_passes"] = IntParam<vtkGeodesicEmbed>(
      "max_passes", "embed-and-verify passes (default 4)", &vtkGeodesicEmbed::SetMaxPasses);
    r[e.info.type] = e;
    StageDef x;
    x.info = { name + "-extract", "blind extraction of the " + name + " watermark", false, {} };
    x.make = [variant]
    {
      auto f = vtkSmartPointer<vtkGeodesicExtract>::New();
      f->SetVariant(variant);
      return f;
    };
    AddExtractParams<vtkGeodesicExtract>(x);
    x.params["trim"] = NumberParam<vtkGeodesicExtract>(
      "trim", "as at embedding (default 0.01)", &vtkGeodesicExtract::SetTrim);
    x.params["equal_area"] = BoolParam<vtkGeodesicExtract>(
      "equal_area", "as at embedding (default false)", &vtkGeodesicExtract::SetEqualAreaStrips);
    x.params["sign_margin"] = NumberParam<vtkGeodesicExtract>("sign_margin",
      "|skewness| below which both axis signs are tried (default 0.05)",
      &vtkGeodesicExtract::SetSignMargin);
    r[x.info.type] = x;
  }
  {
    StageDef e;
    e.info = { "normal-bins-embed",
      "Benedens 1999 normal-bin (EGI) private watermark; writes the owner's record",
      false,
      {} };
    e.make = [] { return vtkSmartPointer<vtkNormalBinEmbed>::New(); };
    AddEmbedParams<vtkNormalBinEmbed>(e);
    e.params["record"] = { { "record", "string", "write the owner's record to this file" },
      [](vtkAlgorithm* a, const std::string& v)
      { As<vtkNormalBinEmbed>(a)->SetRecordFile(v.c_str()); } };
    e.params["avoid_record"] = {
      { "avoid_record", "string", "another mark's record: do not use bins overlapping its bins" },
      [](vtkAlgorithm* a, const std::string& v)
      { As<vtkNormalBinEmbed>(a)->SetAvoidRecordFile(v.c_str()); }
    };
    e.params["centres"] = { { "centres", "string", "spread (default), icosahedron or key" },
      [](vtkAlgorithm* a, const std::string& v)
      {
        if (v != "spread" && v != "icosahedron" && v != "key")
          BadValue(v, "'spread', 'icosahedron' or 'key'");
        As<vtkNormalBinEmbed>(a)->SetCentres(v == "icosahedron" ? 0 : v == "spread" ? 1 : 2);
      } };
    e.params["bins"] = IntParam<vtkNormalBinEmbed>(
      "bins", "candidate bins n (spread, key; default 100)", &vtkNormalBinEmbed::SetNumberOfBins);
    e.params["level"] = IntParam<vtkNormalBinEmbed>(
      "level", "icosahedron subdivisions (default 2: 162 bins)", &vtkNormalBinEmbed::SetLevel);
    e.params["radius"] = NumberParam<vtkNormalBinEmbed>("radius",
      "bin radius in degrees, capped for non-overlap (default 10)",
      &vtkNormalBinEmbed::SetRadiusDegrees);
    e.params["alpha"] = NumberParam<vtkNormalBinEmbed>("alpha",
      "largest turn of a normal outside the marked bins, degrees (default 5)",
      &vtkNormalBinEmbed::SetAlphaDegrees);
    e.params["beta"] = NumberParam<vtkNormalBinEmbed>("beta",
      "largest turn of a normal in a marked bin, degrees (default 10)",
      &vtkNormalBinEmbed::SetBetaDegrees);
    e.params["w1"] = NumberParam<vtkNormalBinEmbed>(
      "w1", "weight of the radius term; w2 = 1 - w1 (default 0.4)", &vtkNormalBinEmbed::SetW1);
    e.params["iterations"] = IntParam<vtkNormalBinEmbed>(
      "iterations", "passes over the vertices (default 3)", &vtkNormalBinEmbed::SetIterations);
    e.params["refinements"] = IntParam<vtkNormalBinEmbed>("refinements",
      "searches per vertex and pass (default 2)",
      &vtkNormalBinEmbed::SetRefinements);
    e.params["search_range"] = NumberParam<vtkNormalBinEmbed>("search_range",
      "search range delta in mean edge lengths (default 0.1)",
      &vtkNormalBinEmbed::SetSearchRange);
    e.params["reduce_range"] = BoolParam<vtkNormalBinEmbed>("reduce_range",
      "halve delta after each pass (default false)",
      &vtkNormalBinEmbed::SetReduceRange);
    e.params["optimiser"] = {
      { "optimiser",
        "string",
        "nlopt algorithm: neldermead (default), sbplx, cobyla, bobyqa, praxis" },
      [](vtkAlgorithm* a, const std::string& v)
      {
        try
        {
          meshmark::ParseSimplexAlgorithm(v);
        }
        catch (const std::invalid_argument&)
        {
          BadValue(v, "neldermead, sbplx, cobyla, bobyqa or praxis");
        }
        As<vtkNormalBinEmbed>(a)->SetOptimiser(v.c_str());
      }
    };
    e.params["max_evaluations"] = IntParam<vtkNormalBinEmbed>("max_evaluations",
      "cost evaluations per search (default 40)",
      &vtkNormalBinEmbed::SetMaxEvaluations);
    e.params["mean_cost"] = BoolParam<vtkNormalBinEmbed>("mean_cost",
      "mean of the face costs instead of their maximum (default false)",
      &vtkNormalBinEmbed::SetMeanCost);
    e.params["area_weighted"] = BoolParam<vtkNormalBinEmbed>("area_weighted",
      "area-weighted centres of mass (default false)",
      &vtkNormalBinEmbed::SetAreaWeighted);
    e.params["equal_regions"] = BoolParam<vtkNormalBinEmbed>("equal_regions",
      "turn each bin so its centre of mass lies on the y axis (default false)",
      &vtkNormalBinEmbed::SetEqualRegions);
    e.params["stable_bins"] = BoolParam<vtkNormalBinEmbed>("stable_bins",
      "only bins likely to survive carry bits (default false)",
      &vtkNormalBinEmbed::SetPreferStableBins);
    r[e.info.type] = e;
    StageDef x;
    x.info = { "normal-bins-extract",
      "extraction of the normal-bins watermark with the owner's record (registration first)",
      false,
      {} };
    x.make = [] { return vtkSmartPointer<vtkNormalBinExtract>::New(); };
    AddExtractParams<vtkNormalBinExtract>(x);
    x.params["record"] = { { "record", "string", "the owner's record written at embedding" },
      [](vtkAlgorithm* a, const std::string& v)
      { As<vtkNormalBinExtract>(a)->SetRecordFile(v.c_str()); } };
    x.params["max_residual"] = NumberParam<vtkNormalBinExtract>("max_residual",
      "largest registration residual of a matching mesh, fraction of the diagonal (default 0.01)",
      &vtkNormalBinExtract::SetMaxResidual);
    x.params["min_inliers"] = NumberParam<vtkNormalBinExtract>("min_inliers",
      "smallest fraction of reference points on the suspect's surface (default 0.5)",
      &vtkNormalBinExtract::SetMinInliers);
    x.params["skip_registration"] = BoolParam<vtkNormalBinExtract>("skip_registration",
      "the suspect is in the original's pose (default false)",
      &vtkNormalBinExtract::SetSkipRegistration);
    // Its failures are about its inputs: the record (missing, damaged,
    // another key) or a mesh that does not match it.
    x.failure = RunError::Input;
    r[x.info.type] = x;
  }
  {
    StageDef s;
    s.info = { "moment-align",
      "volume-moment alignment: centre and principal axes to the origin and coordinate axes",
      false,
      {} };
    s.make = [] { return vtkSmartPointer<vtkMomentAlignment>::New(); };
    s.params["inverse"] = BoolParam<vtkMomentAlignment>("inverse",
      "undo the alignment recorded in the input's AlignmentMatrix (default false)",
      &vtkMomentAlignment::SetInverse);
    r["moment-align"] = s;
  }
  {
    StageDef s;
    s.info = { "normal-consistency",
      "consistent outward face orientation (Benedens E1); cell array Normals",
      false,
      {} };
    s.make = [] { return vtkSmartPointer<vtkNormalConsistency>::New(); };
    s.params["rule"] = { { "rule", "string", "connectivity (default) or centre (the paper's)" },
      [](vtkAlgorithm* a, const std::string& v)
      {
        if (v != "connectivity" && v != "centre")
          BadValue(v, "'connectivity' or 'centre'");
        As<vtkNormalConsistency>(a)->SetRule(v == "connectivity" ? 0 : 1);
      } };
    r["normal-consistency"] = s;
  }
  {
    StageDef s;
    s.info = { "normal-binning",
      "bins of face normals (Benedens E2; input oriented by normal-consistency): cell array "
      "BinId; port 1 the orientation histogram (BinArea, BinSelectedOrder, BinEligible)",
      false,
      {} };
    s.make = [] { return vtkSmartPointer<vtkNormalBinning>::New(); };
    s.params["centres"] = { { "centres", "string", "spread (default), icosahedron or key" },
      [](vtkAlgorithm* a, const std::string& v)
      {
        if (v != "spread" && v != "icosahedron" && v != "key")
          BadValue(v, "'spread', 'icosahedron' or 'key'");
        As<vtkNormalBinning>(a)->SetCentres(v == "icosahedron" ? 0 : v == "spread" ? 1 : 2);
      } };
    s.params["bins"] = IntParam<vtkNormalBinning>(
      "bins", "candidate bins (spread, key; default 100)", &vtkNormalBinning::SetNumberOfBins);
    s.params["level"] = IntParam<vtkNormalBinning>(
      "level", "icosahedron subdivisions (default 2: 162 bins)", &vtkNormalBinning::SetLevel);
    s.params["radius"] = NumberParam<vtkNormalBinning>(
      "radius", "bin radius in degrees (default 10)", &vtkNormalBinning::SetRadiusDegrees);
    s.params["selected"] = IntParam<vtkNormalBinning>("selected",
      "bits whose bins to show in BinSelectedOrder (needs key; default 0)",
      &vtkNormalBinning::SetSelectedBins);
    s.params["stable_bins"] = BoolParam<vtkNormalBinning>("stable_bins",
      "only bins likely to survive are eligible (default false)",
      &vtkNormalBinning::SetPreferStableBins);
    s.params["key"] = { { "key", "secret", "the key that orders the bins" },
      [](vtkAlgorithm* a, const std::string& v) { As<vtkNormalBinning>(a)->SetKeyBytes(v); } };
    r["normal-binning"] = s;
  }
  {
    StageDef s;
    s.info = { "geodesic-distance",
      "fast-marching geodesic distance from the key-driven source (point array GeodesicDistance)",
      false,
      {} };
    s.make = [] { return vtkSmartPointer<vtkFastMarchingGeodesic>::New(); };
    s.params["key"] = { { "key", "secret", "the key that drives the source" },
      [](vtkAlgorithm* a, const std::string& v)
      { As<vtkFastMarchingGeodesic>(a)->SetKeyBytes(v); } };
    s.params["unfold"] = BoolParam<vtkFastMarchingGeodesic>("unfold",
      "split obtuse angles by unfolding (default true)",
      &vtkFastMarchingGeodesic::SetUnfoldObtuse);
    r["geodesic-distance"] = s;
  }
  {
    StageDef s;
    s.info = { "geodesic-strips",
      "iso-geodesic strips of equal width from GeodesicDistance (point array StripId)",
      false,
      {} };
    s.make = [] { return vtkSmartPointer<vtkGeodesicStrips>::New(); };
    s.params["strips"] = IntParam<vtkGeodesicStrips>(
      "strips", "number of strips (default 64)", &vtkGeodesicStrips::SetNumberOfStrips);
    s.params["trim"] = NumberParam<vtkGeodesicStrips>("trim",
      "fraction of the surface area ignored at each end (default 0.01)",
      &vtkGeodesicStrips::SetTrim);
    r["geodesic-strips"] = s;
  }
  {
    StageDef s;
    s.info = {
      "noise", "benchmark noise: coordinates += A % of the mean vertex-centroid distance", false, {}
    };
    s.make = [] { return vtkSmartPointer<vtkNoiseAttack>::New(); };
    s.params["amplitude"] = NumberParam<vtkNoiseAttack>(
      "amplitude", "A in percent (default 0.1)", &vtkNoiseAttack::SetAmplitude);
    s.params["distribution"] = { { "distribution", "string", "uniform (default) or gaussian" },
      [](vtkAlgorithm* a, const std::string& v)
      {
        if (v != "uniform" && v != "gaussian")
          BadValue(v, "'uniform' or 'gaussian'");
        As<vtkNoiseAttack>(a)->SetDistribution(v == "uniform" ? 0 : 1);
      } };
    s.params["seed"] = SeedParam<vtkNoiseAttack>(&vtkNoiseAttack::SetSeed);
    r["noise"] = s;
  }
  {
    StageDef s;
    s.info = { "similarity", "random rotation, translation and uniform scale", false, {} };
    s.make = [] { return vtkSmartPointer<vtkSimilarityAttack>::New(); };
    s.params["seed"] = SeedParam<vtkSimilarityAttack>(&vtkSimilarityAttack::SetSeed);
    r["similarity"] = s;
  }
  {
    StageDef s;
    s.info = { "reorder", "random permutation of vertex and face order", false, {} };
    s.make = [] { return vtkSmartPointer<vtkReorderAttack>::New(); };
    s.params["seed"] = SeedParam<vtkReorderAttack>(&vtkReorderAttack::SetSeed);
    r["reorder"] = s;
  }
  {
    StageDef s;
    s.info = { "smooth", "benchmark Laplacian smoothing (uniform weights)", false, {} };
    s.make = [] { return vtkSmartPointer<vtkSmoothAttack>::New(); };
    s.params["iterations"] = IntParam<vtkSmoothAttack>(
      "iterations", "number of iterations N (default 10)", &vtkSmoothAttack::SetIterations);
    s.params["lambda"] =
      NumberParam<vtkSmoothAttack>("lambda", "step (default 0.1)", &vtkSmoothAttack::SetLambda);
    r["smooth"] = s;
  }
  {
    StageDef s;
    s.info = { "sinc-smooth", "VTK windowed-sinc smoothing", false, {} };
    s.make = [] { return vtkSmartPointer<vtkSincSmoothAttack>::New(); };
    s.params["iterations"] = IntParam<vtkSincSmoothAttack>(
      "iterations", "iterations (default 20)", &vtkSincSmoothAttack::SetIterations);
    s.params["pass_band"] = NumberParam<vtkSincSmoothAttack>(
      "pass_band", "pass band (default 0.1)", &vtkSincSmoothAttack::SetPassBand);
    r["sinc-smooth"] = s;
  }
  {
    StageDef s;
    s.info = { "quantize", "round coordinates to a 2^R grid over the bounding box", false, {} };
    s.make = [] { return vtkSmartPointer<vtkQuantizeAttack>::New(); };
    s.params["bits"] = IntParam<vtkQuantizeAttack>(
      "bits", "bits R per axis (default 9)", &vtkQuantizeAttack::SetBits);
    r["quantize"] = s;
  }
  {
    StageDef s;
    s.info = {
      "simplify", "edge-collapse simplification removing a percentage of the faces", false, {}
    };
    s.make = [] { return vtkSmartPointer<vtkSimplifyAttack>::New(); };
    s.params["percent"] = NumberParam<vtkSimplifyAttack>(
      "percent", "percentage of faces removed (default 50)", &vtkSimplifyAttack::SetPercent);
    s.params["method"] = { { "method", "string", "qem (default, VTK) or lindstrom-turk (CGAL)" },
      [](vtkAlgorithm* a, const std::string& v)
      {
        if (v != "qem" && v != "lindstrom-turk")
          BadValue(v, "'qem' or 'lindstrom-turk'");
        As<vtkSimplifyAttack>(a)->SetMethod(v == "qem" ? 0 : 1);
      } };
    r["simplify"] = s;
  }
  {
    StageDef s;
    s.info = {
      "cluster", "grid vertex clustering removing about a percentage of the faces", false, {}
    };
    s.make = [] { return vtkSmartPointer<vtkClusterAttack>::New(); };
    s.params["percent"] = NumberParam<vtkClusterAttack>(
      "percent", "target percentage of faces removed (default 30)", &vtkClusterAttack::SetPercent);
    r["cluster"] = s;
  }
  {
    StageDef s;
    s.info = { "subdivide", "one subdivision iteration: midpoint, loop or sqrt3", false, {} };
    s.make = [] { return vtkSmartPointer<vtkSubdivideAttack>::New(); };
    s.params["scheme"] = { { "scheme", "string", "midpoint (default), loop or sqrt3" },
      [](vtkAlgorithm* a, const std::string& v)
      {
        const int k = v == "midpoint" ? 0 : v == "loop" ? 1 : v == "sqrt3" ? 2 : -1;
        if (k < 0)
          BadValue(v, "'midpoint', 'loop' or 'sqrt3'");
        As<vtkSubdivideAttack>(a)->SetScheme(k);
      } };
    r["subdivide"] = s;
  }
  {
    StageDef s;
    s.info = {
      "remesh", "CGAL isotropic remeshing to a multiple of the mean edge length", false, {}
    };
    s.make = [] { return vtkSmartPointer<vtkRemeshAttack>::New(); };
    s.params["edge_factor"] = NumberParam<vtkRemeshAttack>("edge_factor",
      "target edge length / mean edge length (default 1)",
      &vtkRemeshAttack::SetEdgeFactor);
    r["remesh"] = s;
  }
  {
    StageDef s;
    s.info = { "crop", "cut by a random plane removing a percentage of the vertices", false, {} };
    s.make = [] { return vtkSmartPointer<vtkCropAttack>::New(); };
    s.params["percent"] = NumberParam<vtkCropAttack>(
      "percent", "percentage of vertices removed (default 10)", &vtkCropAttack::SetPercent);
    s.params["seed"] = SeedParam<vtkCropAttack>(&vtkCropAttack::SetSeed);
    r["crop"] = s;
  }
  for (auto& kv : r)
    for (auto& p : kv.second.params)
      kv.second.info.params.push_back(p.second.info);
  return r;
}

const std::map<std::string, StageDef>& Registry()
{
  static const auto r = MakeRegistry();
  return r;
}

const StageDef& FindStageDef(const std::string& type, const std::string& at)
{
  auto reg = Registry().find(type);
  if (reg == Registry().end())
  {
    std::string known;
    for (const auto& kv : Registry())
      known += (known.empty() ? "" : ", ") + kv.first;
    throw PipelineError(at + ": unknown stage type '" + type + "' (known: " + known + ")");
  }
  return reg->second;
}

void SetStageParam(const StageDef& st,
  vtkAlgorithm* algo,
  const std::string& name,
  const std::string& value,
  const std::string& at)
{
  auto p = st.params.find(name);
  if (p == st.params.end())
  {
    std::string known;
    for (const auto& kv : st.params)
      known += (known.empty() ? "" : ", ") + kv.first;
    throw PipelineError(
      at + ": unknown parameter '" + name + "' (known: " + (known.empty() ? "none" : known) + ")");
  }
  try
  {
    p->second.set(algo, value);
  }
  catch (const std::invalid_argument& e)
  {
    throw PipelineError(at + ": parameter '" + name + "': " + e.what());
  }
}

// ${var} and ${var:-default} substitution; `whole_unset` tells whether the
// value was exactly one reference to an unset variable without default.
std::string Substitute(const std::string& s,
  const Variables& vars,
  bool& whole_unset,
  const std::string& where)
{
  whole_unset = false;
  std::string out;
  std::size_t i = 0;
  while (i < s.size())
  {
    if (s.compare(i, 2, "${") != 0)
    {
      out.push_back(s[i++]);
      continue;
    }
    const std::size_t close = s.find('}', i);
    if (close == std::string::npos)
      throw PipelineError(where + ": unterminated '${' in '" + s + "'");
    std::string ref = s.substr(i + 2, close - i - 2);
    std::string def;
    bool hasDefault = false;
    const std::size_t dash = ref.find(":-");
    if (dash != std::string::npos)
    {
      def = ref.substr(dash + 2);
      ref = ref.substr(0, dash);
      hasDefault = true;
    }
    auto it = vars.find(ref);
    if (it != vars.end())
      out += it->second;
    else if (hasDefault)
      out += def;
    else if (i == 0 && close + 1 == s.size())
    {
      whole_unset = true;
      return "";
    }
    else
      throw PipelineError(where + ": variable '" + ref + "' is not set");
    i = close + 1;
  }
  return out;
}

class ProgressPrinter : public vtkCommand
{
public:
  static ProgressPrinter* New() { return new ProgressPrinter; }
  std::string Label;
  bool Tty = false;
  std::chrono::steady_clock::time_point Start;
  int LastPercent = -1;
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::StartEvent)
    {
      Start = std::chrono::steady_clock::now();
      LastPercent = -1;
    }
    else if (event == vtkCommand::ProgressEvent && Tty)
    {
      const int pc = static_cast<int>(100.0 * *static_cast<double*>(data));
      if (pc != LastPercent)
      {
        std::fprintf(stderr, "\r%-24s %3d%%", Label.c_str(), pc);
        LastPercent = pc;
      }
    }
    else if (event == vtkCommand::EndEvent)
    {
      const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
      if (Tty)
        std::fprintf(stderr, "\r%-24s done %.2f s\n", Label.c_str(), s);
      else if (s > 1.0)
        std::fprintf(stderr, "%s: done in %.1f s\n", Label.c_str(), s);
    }
  }
};
} // namespace

vtkSmartPointer<vtkAlgorithm> MakeStage(const std::string& type,
  const std::map<std::string, std::string>& params)
{
  const std::string at = "stage " + type;
  const StageDef& st = FindStageDef(type, at);
  vtkSmartPointer<vtkAlgorithm> algo = st.make();
  for (const auto& kv : params)
    SetStageParam(st, algo, kv.first, kv.second, at);
  return algo;
}

std::vector<StageInfo> ListStageTypes()
{
  std::vector<StageInfo> out;
  for (const auto& kv : Registry())
    out.push_back(kv.second.info);
  return out;
}

struct Pipeline::Impl
{
  struct Node
  {
    std::string id, type;
    vtkSmartPointer<vtkAlgorithm> algo;
    vtkSmartPointer<vtkMeshMarkErrorObserver> errors;
    RunError::Kind failure;
    bool consumed = false;
  };
  std::string name;
  std::vector<Node> nodes;
  std::vector<std::string> warnings;
  Node* Find(const std::string& id)
  {
    for (auto& n : nodes)
      if (n.id == id)
        return &n;
    return nullptr;
  }
};

Pipeline::Pipeline(const nlohmann::json& d, const Variables& vars)
  : P(new Impl)
{
  if (!d.is_object() || !d.contains("stages") || !d["stages"].is_array())
    throw PipelineError("a pipeline is a JSON object with a \"stages\" array");
  for (auto it = d.begin(); it != d.end(); ++it)
    if (it.key() != "name" && it.key() != "stages" && it.key() != "description")
      throw PipelineError("unknown pipeline key '" + it.key() + "'");
  P->name = d.value("name", std::string("pipeline"));
  std::string previous;
  std::size_t index = 0;
  for (const auto& s : d["stages"])
  {
    ++index;
    if (!s.is_object())
      throw PipelineError("stage " + std::to_string(index) + " is not a JSON object");
    for (auto it = s.begin(); it != s.end(); ++it)
      if (it.key() != "id" && it.key() != "type" && it.key() != "input" && it.key() != "params" &&
          it.key() != "when")
        throw PipelineError("stage " + std::to_string(index) + ": unknown key '" + it.key() + "'");
    if (!s.contains("type") || !s["type"].is_string())
      throw PipelineError("stage " + std::to_string(index) + " has no \"type\"");
    bool unset;
    const std::string where = "stage " + std::to_string(index);
    const std::string type = Substitute(s["type"].get<std::string>(), vars, unset, where);
    const std::string id = s.value("id", type + std::to_string(index));
    const std::string at = "stage '" + id + "' (" + type + ")";
    if (s.contains("when"))
    {
      if (!s["when"].is_string())
        throw PipelineError(at + ": \"when\" must name a variable");
      if (!vars.count(s["when"].get<std::string>()))
        continue;
    }
    const StageDef& st = FindStageDef(type, at);
    if (P->Find(id))
      throw PipelineError(at + ": duplicate stage id '" + id + "'");
    Impl::Node node;
    node.id = id;
    node.type = type;
    node.algo = st.make();
    node.failure = st.failure;
    node.errors = vtkSmartPointer<vtkMeshMarkErrorObserver>::New();
    node.errors->Watch(node.algo);

    if (s.contains("params"))
    {
      if (!s["params"].is_object())
        throw PipelineError(at + ": \"params\" must be an object");
      for (auto it = s["params"].begin(); it != s["params"].end(); ++it)
      {
        std::string value;
        if (it->is_string())
        {
          value =
            Substitute(it->get<std::string>(), vars, unset, at + " parameter '" + it.key() + "'");
          if (unset)
            continue; // left at the stage's default (shipped pipelines rely on it)
        }
        else if (it->is_boolean())
          value = it->get<bool>() ? "true" : "false";
        else if (it->is_number())
          value = it->dump();
        else
          throw PipelineError(
            at + ": parameter '" + it.key() + "' must be a string, number or boolean");
        SetStageParam(st, node.algo, it.key(), value, at);
      }
    }

    // Connection: "input": "id" or "id:port"; default the previous stage.
    std::string input = previous;
    if (s.contains("input"))
    {
      if (s["input"].is_null())
        input.clear();
      else if (s["input"].is_string())
        input = Substitute(s["input"].get<std::string>(), vars, unset, at);
      else
        throw PipelineError(at + ": \"input\" must be a stage id");
    }
    if (st.info.source)
    {
      if (s.contains("input") && !s["input"].is_null())
        throw PipelineError(at + ": a " + type + " stage takes no input");
    }
    else
    {
      if (input.empty())
        throw PipelineError(at + ": needs an input stage");
      int port = 0;
      std::string srcId = input;
      const auto colon = input.rfind(':');
      if (colon != std::string::npos)
      {
        srcId = input.substr(0, colon);
        try
        {
          port = std::stoi(input.substr(colon + 1));
        }
        catch (...)
        {
          throw PipelineError(at + ": bad input port in '" + input + "'");
        }
      }
      Impl::Node* src = P->Find(srcId);
      if (!src)
        throw PipelineError(at + ": input '" + srcId + "' is not an earlier stage");
      if (port < 0 || port >= src->algo->GetNumberOfOutputPorts())
        throw PipelineError(
          at + ": stage '" + srcId + "' has no output port " + std::to_string(port));
      node.algo->SetInputConnection(src->algo->GetOutputPort(port));
      src->consumed = true;
    }
    previous = id;
    P->nodes.push_back(std::move(node));
  }
  if (P->nodes.empty())
    throw PipelineError("the pipeline has no stages");
}

Pipeline::~Pipeline() = default;
Pipeline::Pipeline(Pipeline&&) noexcept = default;

const std::string& Pipeline::Name() const
{
  return P->name;
}

vtkAlgorithm* Pipeline::Stage(const std::string& id) const
{
  auto* n = P->Find(id);
  return n ? n->algo.Get() : nullptr;
}

std::string Pipeline::StageType(const std::string& id) const
{
  auto* n = P->Find(id);
  return n ? n->type : "";
}

std::vector<std::string> Pipeline::StageIds() const
{
  std::vector<std::string> ids;
  for (const auto& n : P->nodes)
    ids.push_back(n.id);
  return ids;
}

const std::vector<std::string>& Pipeline::Warnings() const
{
  return P->warnings;
}

void Pipeline::ClearMessages()
{
  for (auto& n : P->nodes)
    n.errors->Clear();
  P->warnings.clear();
}

void Pipeline::Run(bool progress)
{
  std::vector<vtkSmartPointer<ProgressPrinter>> printers;
  if (progress)
  {
    const bool tty = isatty(fileno(stderr));
    for (auto& n : P->nodes)
    {
      auto pr = vtkSmartPointer<ProgressPrinter>::New();
      pr->Label = n.id;
      pr->Tty = tty;
      n.algo->AddObserver(vtkCommand::StartEvent, pr);
      n.algo->AddObserver(vtkCommand::ProgressEvent, pr);
      n.algo->AddObserver(vtkCommand::EndEvent, pr);
      printers.push_back(pr);
    }
  }
  auto firstError = [&]() -> const Impl::Node*
  {
    for (const auto& n : P->nodes)
      if (n.errors->HasError())
        return &n;
    return nullptr;
  };
  // Everything but the writers first: a writer must not run (and leave a
  // file) when a stage before it failed.
  for (int writers = 0; writers < 2; ++writers)
    for (auto& n : P->nodes)
    {
      const bool isWriter = n.type == "write";
      if (isWriter != (writers == 1))
        continue;
      n.algo->Update();
      if (const Impl::Node* bad = firstError())
        throw RunError(bad->failure, bad->errors->GetErrors().front());
    }
  P->warnings.clear();
  for (const auto& n : P->nodes)
    for (const auto& w : n.errors->GetWarnings())
      P->warnings.push_back(w);
  for (auto& n : P->nodes)
    for (auto& pr : printers)
      n.algo->RemoveObserver(pr);
}
} // namespace meshmark
