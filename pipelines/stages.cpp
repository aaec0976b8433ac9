// SPDX-License-Identifier: GPL-3.0-or-later
// Every pipeline stage, described once: type, VTK class, ports and
// parameters (their domains from param_description.h, the methods' from
// method_description.h), each parameter bound to its VTK property's setter
// and getter by name (MM_PARAM), so that a description and the property it
// sets cannot drift apart. The `meshmark run` registry, `meshmark stages`
// and the ParaView plugin's XML read these.
#include "stage_bindings.h"
#include "stage_registry.h"

#include "description/method_description.h"
#include "vtkAlgorithm.h"
#include "vtkAverageAttack.h"
#include "vtkClusterAttack.h"
#include "vtkCropAttack.h"
#include "vtkFastMarchingGeodesic.h"
#include "vtkGeodesicStrips.h"
#include "vtkMSDM2.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshMarkRestore.h"
#include "vtkMeshMarkWriter.h"
#include "vtkMeshSanitize.h"
#include "vtkMomentAlignment.h"
#include "vtkNoiseAttack.h"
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
#include "vtkSurfaceDistance.h"

#include <cctype>
#include <limits>
#include <stdexcept>

namespace meshmark
{
namespace
{
ParamDescription WrittenFile(ParamDescription p)
{
  p.written = true;
  return p;
}
} // namespace

namespace detail
{
// The properties every method filter has.
Bindings EmbedCommon()
{
  return { MM_BIND_SECRET(vtkMeshMarkEmbedFilter, KeyBytes),
    MM_BIND(vtkMeshMarkEmbedFilter, KeyFile),
    MM_BIND(vtkMeshMarkEmbedFilter, PayloadHex),
    MM_BIND(vtkMeshMarkEmbedFilter, NumberOfBits),
    MM_BIND(vtkMeshMarkEmbedFilter, ErrorCorrection),
    MM_BIND(vtkMeshMarkEmbedFilter, Strength),
    MM_BIND(vtkMeshMarkEmbedFilter, Diagnostics) };
}
Bindings ExtractCommon()
{
  return { MM_BIND_SECRET(vtkMeshMarkExtractFilter, KeyBytes),
    MM_BIND(vtkMeshMarkExtractFilter, KeyFile),
    MM_BIND(vtkMeshMarkExtractFilter, NumberOfBits),
    MM_BIND(vtkMeshMarkExtractFilter, ErrorCorrection),
    MM_BIND(vtkMeshMarkExtractFilter, Strength),
    MM_BIND(vtkMeshMarkExtractFilter, ExpectedPayloadHex),
    MM_BIND(vtkMeshMarkExtractFilter, FalseAlarm) };
}
Bindings With(Bindings a, const Bindings& b)
{
  a.insert(b.begin(), b.end());
  return a;
}

namespace
{
template<class T>
std::function<vtkSmartPointer<vtkAlgorithm>()> Factory()
{
  return [] { return vtkSmartPointer<T>::New(); };
}

class Registry
{
public:
  // A stage from its description; each parameter bound through `props`.
  void Add(StageDescription d,
    std::function<vtkSmartPointer<vtkAlgorithm>()> make,
    const Bindings& props)
  {
    StageEntry e;
    for (const auto& p : d.params)
    {
      auto b = props.find(p.property);
      if (b == props.end())
        throw std::logic_error(
          "stage " + d.type + ": no binding for the property " + p.property + " of " + p.name);
      e.bindings[p.name] = b->second;
    }
    e.description = std::move(d);
    e.make = std::move(make);
    const std::string type = e.description.type;
    if (!Entries.emplace(type, std::move(e)).second)
      throw std::logic_error("stage " + type + " described twice");
    Order.push_back(type);
  }
  std::map<std::string, StageEntry> Entries;
  std::vector<std::string> Order;
};

// "geodesic-var" -> "Geodesic Var".
std::string Title(const std::string& name)
{
  std::string o;
  bool up = true;
  for (char c : name)
  {
    if (c == '-')
    {
      o += ' ';
      up = true;
      continue;
    }
    o += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    up = false;
  }
  return o;
}

PortDescription Port(const char* name, const char* help, bool optional = false)
{
  return { name, help, optional };
}
const PortDescription kMesh = { "Input", "a triangle mesh", false };
const PortDescription kOutMesh = { "Output", "the mesh", false };

StageDescription Stage(const char* type,
  const char* vtk_class,
  const char* label,
  const char* help,
  std::vector<ParamDescription> params = {})
{
  StageDescription d;
  d.type = type;
  d.vtk_class = vtk_class;
  d.label = std::string("MeshMark ") + label;
  d.help = help;
  d.inputs = { kMesh };
  d.outputs = { kOutMesh };
  d.params = std::move(params);
  return d;
}

// Seeds are non-negative 64-bit integers below 2^63 (as pipelines write them).
constexpr double kMaxSeed = static_cast<double>(std::numeric_limits<long long>::max());

ParamDescription SeedParam()
{
  ParamDescription p =
    IntegerParam("seed", "Seed", 0, 0, kMaxSeed, "seed of the attack's randomness");
  return p;
}

// A level series (time steps) on an attack with a numeric level.
std::vector<ParamDescription> SeriesParams(const char* example)
{
  return {
    StringParam("level_series",
      "LevelSeries",
      "",
      (std::string("levels as a time series, e.g. \"") + example +
        "\": time step k applies the k-th (ParaView scrubs through them)")
        .c_str()),
    StringParam(
      "seed_series", "SeedSeries", "", "the seeds of those time steps, one per level (empty: seed)")
  };
}
std::vector<ParamDescription> Plus(std::vector<ParamDescription> a,
  const std::vector<ParamDescription>& b)
{
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void AddMethodStages(Registry& r)
{
  MethodClasses classes;
  AddMethodClasses(classes);
  for (const MethodDescription& m : Methods())
    for (ParamUse use : { ParamUse::Embed, ParamUse::Extract })
    {
      const bool embed = use == ParamUse::Embed;
      const std::string cls = embed ? m.embed_class : m.extract_class;
      auto c = classes.find(cls);
      if (c == classes.end())
        throw std::logic_error("method " + m.name + ": no stage binding for " + cls);
      StageDescription d;
      d.type = embed ? m.EmbedStage() : m.ExtractStage();
      d.vtk_class = cls;
      d.method = m.name;
      d.label = "MeshMark " + Title(m.name) + (embed ? " Embed" : " Extract");
      d.help =
        embed ? m.title + " (embedding)"
              : (m.blind ? "blind extraction: " : "extraction with the owner's record: ") + m.title;
      d.inputs = { Port("Input", embed ? "the mesh to mark" : "the suspect mesh") };
      if (embed)
        d.outputs = { Port("Output", "the watermarked mesh: moved points, nothing added"),
          Port("Diagnostics", "the same with diagnostic arrays (with diagnostics on)") };
      else
        d.outputs = { Port(
          "Output", "the input with the regions read and the results as field data") };
      d.params = m.StageParams(use);
      const MethodClass& mc = c->second;
      if (mc.has_variant) // the class's Variant, set by the description
        d.fixed = { { "Variant", std::to_string(m.variant) } };
      if (!m.blind && !embed)
        d.failure = RunError::Input; // the record, or a mesh that does not match it
      const int variant = m.variant;
      r.Add(
        d, [make = mc.make, variant] { return make(variant); }, mc.props);
    }
}

Registry MakeRegistry()
{
  Registry r;
  {
    auto d = Stage("read",
      "vtkMeshMarkReader",
      "Reader",
      "read a mesh file",
      { FileParam("file", "FileName", true, "the file to read"),
        BooleanParam("require_faces",
          "RequireFaces",
          "refuse a file without polygonal faces (off: points and lines too)") });
    d.params[1].default_value = "true";
    d.help = std::string("read a mesh file (") + vtkMeshMarkReader::SupportedExtensions() + ")";
    d.inputs.clear();
    d.failure = RunError::Input;
    r.Add(d,
      Factory<vtkMeshMarkReader>(),
      { MM_BIND(vtkMeshMarkReader, FileName), MM_BIND(vtkMeshMarkReader, RequireFaces) });
  }
  {
    auto d = Stage("write",
      "vtkMeshMarkWriter",
      "Writer",
      "write a mesh file",
      { WrittenFile(FileParam("file", "FileName", true, "the file to write (atomically)")) });
    d.help = std::string("write a mesh file atomically (") +
             vtkMeshMarkWriter::SupportedExtensions() + ")";
    d.outputs.clear();
    d.failure = RunError::Output;
    r.Add(d, Factory<vtkMeshMarkWriter>(), { MM_BIND(vtkMeshMarkWriter, FileName) });
  }
  {
    auto d = Stage("sanitize",
      "vtkMeshSanitize",
      "Sanitize",
      "triangulate; drop degenerate and duplicate faces and unreferenced vertices",
      { BooleanParam("merge_points", "MergePoints", "merge coincident vertices"),
        NumberParam("merge_tolerance",
          "MergeTolerance",
          0,
          0,
          0.1,
          "merge distance as a fraction of the bounding-box diagonal"),
        BooleanParam("drop_duplicates", "DropDuplicateFaces", "drop duplicate faces") });
    d.params[2].default_value = "true";
    d.failure = RunError::Input;
    r.Add(d,
      Factory<vtkMeshSanitize>(),
      { MM_BIND(vtkMeshSanitize, MergePoints),
        MM_BIND(vtkMeshSanitize, MergeTolerance),
        MM_BIND(vtkMeshSanitize, DropDuplicateFaces) });
  }
  AddMethodStages(r);
  r.Add(Stage("moment-align",
          "vtkMomentAlignment",
          "Moment Alignment",
          "volume-moment alignment: centre and principal axes to the origin and coordinate axes",
          { BooleanParam(
            "inverse", "Inverse", "undo the alignment recorded in the input's AlignmentMatrix") }),
    Factory<vtkMomentAlignment>(),
    { MM_BIND(vtkMomentAlignment, Inverse) });
  r.Add(Stage("normal-consistency",
          "vtkNormalConsistency",
          "Normal Consistency",
          "consistent outward face orientation (Benedens E1); cell array Normals",
          { ChoiceParam("rule",
            "Rule",
            { "connectivity", "centre" },
            "connectivity",
            "by propagation over the connectivity, or the paper's centre-of-mass rule") }),
    Factory<vtkNormalConsistency>(),
    { MM_BIND(vtkNormalConsistency, Rule) });
  {
    auto d = Stage("normal-binning",
      "vtkNormalBinning",
      "Normal Binning",
      "bins of face normals (Benedens E2; input oriented by normal-consistency): cell array "
      "BinId; port 1 the orientation histogram (BinArea, BinSelectedOrder, BinEligible)",
      { ChoiceParam("centres",
          "Centres",
          { "icosahedron", "spread", "key" },
          "spread",
          "bin centres: a subdivided icosahedron, n evenly spread, or drawn from the key"),
        IntegerParam("bins", "NumberOfBins", 100, 1, 10000, "candidate bins (spread, key)"),
        IntegerParam("level", "Level", 2, 0, 5, "icosahedron subdivisions (2: 162 bins)"),
        NumberParam("radius", "RadiusDegrees", 10, 0.01, 90, "bin radius in degrees"),
        IntegerParam("selected",
          "SelectedBins",
          0,
          0,
          10000,
          "bits whose bins to show in BinSelectedOrder (needs the key)"),
        BooleanParam("stable_bins", "PreferStableBins", "only bins likely to survive are eligible"),
        CommonStageParams(ParamUse::Extract)[0],
        CommonStageParams(ParamUse::Extract)[1] });
    d.params[d.params.size() - 2].required = false;
    d.params[d.params.size() - 2].help = "the key that orders the bins (bytes; else key_file)";
    d.outputs.push_back(Port("Histogram", "the orientation histogram: one point per bin"));
    r.Add(d,
      Factory<vtkNormalBinning>(),
      { MM_BIND(vtkNormalBinning, Centres),
        MM_BIND(vtkNormalBinning, NumberOfBins),
        MM_BIND(vtkNormalBinning, Level),
        MM_BIND(vtkNormalBinning, RadiusDegrees),
        MM_BIND(vtkNormalBinning, SelectedBins),
        MM_BIND(vtkNormalBinning, PreferStableBins),
        MM_BIND_SECRET(vtkNormalBinning, KeyBytes),
        MM_BIND(vtkNormalBinning, KeyFile) });
  }
  {
    auto d = Stage("geodesic-distance",
      "vtkFastMarchingGeodesic",
      "Geodesic Distance",
      "fast-marching geodesic distance from the key-driven source (point array GeodesicDistance)",
      { CommonStageParams(ParamUse::Extract)[0],
        CommonStageParams(ParamUse::Extract)[1],
        BooleanParam("unfold", "UnfoldObtuse", "split obtuse angles by unfolding") });
    d.params[0].help = "the key that drives the source (bytes; else key_file)";
    d.params[0].required = false;
    d.params[2].default_value = "true";
    d.inputs.push_back(Port("Source", "a source point (the geodesic source's port 1)", true));
    r.Add(d,
      Factory<vtkFastMarchingGeodesic>(),
      { MM_BIND_SECRET(vtkFastMarchingGeodesic, KeyBytes),
        MM_BIND(vtkFastMarchingGeodesic, KeyFile),
        MM_BIND(vtkFastMarchingGeodesic, UnfoldObtuse) });
  }
  r.Add(Stage("geodesic-strips",
          "vtkGeodesicStrips",
          "Geodesic Strips",
          "iso-geodesic strips of equal width from GeodesicDistance (point array StripId)",
          { IntegerParam("strips", "NumberOfStrips", 64, 1, 4096, "number of strips"),
            NumberParam(
              "trim", "Trim", 0.01, 0, 0.4, "fraction of the surface area ignored at each end") }),
    Factory<vtkGeodesicStrips>(),
    { MM_BIND(vtkGeodesicStrips, NumberOfStrips), MM_BIND(vtkGeodesicStrips, Trim) });

  // Attacks.
  r.Add(
    Stage("noise",
      "vtkNoiseAttack",
      "Noise Attack",
      "benchmark noise: coordinates += A % of the mean vertex-centroid distance",
      { NumberParam("amplitude", "Amplitude", 0.1, 0, 100, "A in percent"),
        ChoiceParam(
          "distribution", "Distribution", { "uniform", "gaussian" }, "uniform", "the noise's law"),
        SeedParam(),
        StringParam("level_series",
          "LevelSeries",
          "",
          "amplitudes as a time series, e.g. \"0.05 0.10 0.30 0.50\": time step k applies the k-th "
          "(ParaView scrubs through them)"),
        StringParam("seed_series",
          "SeedSeries",
          "",
          "the seeds of those time steps, one per level (empty: seed)") }),
    Factory<vtkNoiseAttack>(),
    { MM_BIND(vtkNoiseAttack, Amplitude),
      MM_BIND(vtkNoiseAttack, Distribution),
      MM_BIND(vtkNoiseAttack, Seed),
      MM_BIND(vtkNoiseAttack, LevelSeries),
      MM_BIND(vtkNoiseAttack, SeedSeries) });
  r.Add(Stage("similarity",
          "vtkSimilarityAttack",
          "Similarity Attack",
          "random rotation, translation and uniform scale",
          { SeedParam() }),
    Factory<vtkSimilarityAttack>(),
    { MM_BIND(vtkSimilarityAttack, Seed) });
  r.Add(Stage("reorder",
          "vtkReorderAttack",
          "Reorder Attack",
          "random permutation of vertex and face order",
          { SeedParam() }),
    Factory<vtkReorderAttack>(),
    { MM_BIND(vtkReorderAttack, Seed) });
  r.Add(Stage("smooth",
          "vtkSmoothAttack",
          "Smooth Attack",
          "benchmark Laplacian smoothing (uniform weights)",
          { IntegerParam("iterations", "Iterations", 10, 0, 100000, "number of iterations N"),
            NumberParam("lambda", "Lambda", 0.1, 0, 1, "step") }),
    Factory<vtkSmoothAttack>(),
    { MM_BIND(vtkSmoothAttack, Iterations), MM_BIND(vtkSmoothAttack, Lambda) });
  r.Add(Stage("sinc-smooth",
          "vtkSincSmoothAttack",
          "Sinc Smooth Attack",
          "VTK windowed-sinc smoothing",
          { IntegerParam("iterations", "Iterations", 20, 1, 1000, "iterations"),
            NumberParam("pass_band", "PassBand", 0.1, 0.001, 2, "pass band") }),
    Factory<vtkSincSmoothAttack>(),
    { MM_BIND(vtkSincSmoothAttack, Iterations), MM_BIND(vtkSincSmoothAttack, PassBand) });
  r.Add(Stage("quantize",
          "vtkQuantizeAttack",
          "Quantize Attack",
          "round coordinates to a 2^R grid over the bounding box",
          { IntegerParam("bits", "Bits", 9, 1, 30, "bits R per axis") }),
    Factory<vtkQuantizeAttack>(),
    { MM_BIND(vtkQuantizeAttack, Bits) });
  r.Add(Stage("simplify",
          "vtkSimplifyAttack",
          "Simplify Attack",
          "edge-collapse simplification removing a percentage of the faces",
          Plus({ NumberParam("percent", "Percent", 50, 0, 99.9, "percentage of faces removed"),
                 ChoiceParam("method",
                   "Method",
                   { "qem", "lindstrom-turk" },
                   "qem",
                   "Garland-Heckbert QEM (VTK) or Lindstrom-Turk (CGAL)") },
            SeriesParams("10 30 50 70 90"))),
    Factory<vtkSimplifyAttack>(),
    { MM_BIND(vtkSimplifyAttack, Percent),
      MM_BIND(vtkSimplifyAttack, Method),
      MM_BIND(vtkSimplifyAttack, LevelSeries),
      MM_BIND(vtkSimplifyAttack, SeedSeries) });
  r.Add(
    Stage("cluster",
      "vtkClusterAttack",
      "Cluster Attack",
      "grid vertex clustering removing about a percentage of the faces",
      Plus({ NumberParam("percent", "Percent", 30, 1, 99, "target percentage of faces removed") },
        SeriesParams("15 30 50"))),
    Factory<vtkClusterAttack>(),
    { MM_BIND(vtkClusterAttack, Percent),
      MM_BIND(vtkClusterAttack, LevelSeries),
      MM_BIND(vtkClusterAttack, SeedSeries) });
  r.Add(Stage("subdivide",
          "vtkSubdivideAttack",
          "Subdivide Attack",
          "one subdivision iteration: midpoint, loop or sqrt3",
          { ChoiceParam("scheme",
            "Scheme",
            { "midpoint", "loop", "sqrt3" },
            "midpoint",
            "the subdivision scheme") }),
    Factory<vtkSubdivideAttack>(),
    { MM_BIND(vtkSubdivideAttack, Scheme) });
  r.Add(Stage("remesh",
          "vtkRemeshAttack",
          "Remesh Attack",
          "CGAL isotropic remeshing to a multiple of the mean edge length",
          Plus({ NumberParam("edge_factor",
                 "EdgeFactor",
                 1,
                 0.5,
                 100,
                 "target edge length / mean edge length (from 0.5: at most about 4x the faces)") },
            SeriesParams("1 2"))),
    Factory<vtkRemeshAttack>(),
    { MM_BIND(vtkRemeshAttack, EdgeFactor),
      MM_BIND(vtkRemeshAttack, LevelSeries),
      MM_BIND(vtkRemeshAttack, SeedSeries) });
  r.Add(Stage("crop",
          "vtkCropAttack",
          "Crop Attack",
          "cut by a random plane removing a percentage of the vertices",
          Plus({ NumberParam("percent", "Percent", 10, 0, 99, "percentage of vertices removed"),
                 SeedParam() },
            SeriesParams("10 30 50"))),
    Factory<vtkCropAttack>(),
    { MM_BIND(vtkCropAttack, Percent),
      MM_BIND(vtkCropAttack, Seed),
      MM_BIND(vtkCropAttack, LevelSeries),
      MM_BIND(vtkCropAttack, SeedSeries) });

  // A marked copy put back into the structure the mesh was read with.
  {
    auto d = Stage("restore",
      "vtkMeshMarkRestore",
      "Restore Structure",
      "the mesh as read, its points moved as the marked copy moved them: polygons, unreferenced "
      "points and every array kept, normals recomputed",
      { BooleanParam("merge_points", "MergePoints", "as the sanitize stage that came before"),
        NumberParam("merge_tolerance",
          "MergeTolerance",
          0,
          0,
          0.1,
          "as the sanitize stage that came before") });
    d.inputs = { Port("Original", "the mesh as read (the reader's output)"),
      Port("Marked", "its marked copy (an embedding's output)") };
    r.Add(d,
      Factory<vtkMeshMarkRestore>(),
      { MM_BIND(vtkMeshMarkRestore, MergePoints), MM_BIND(vtkMeshMarkRestore, MergeTolerance) });
  }

  // Collusion: two copies averaged (two inputs).
  {
    auto d = Stage("average",
      "vtkAverageAttack",
      "Average Attack",
      "collusion: two licensees' copies of the same model averaged vertex by vertex",
      { NumberParam("weight", "Weight", 0.5, 0, 1, "weight of the second copy (0.5: the mean)") });
    d.inputs = { Port("Input", "a marked copy"),
      Port("Other", "another marked copy of the same model (the same vertices)") };
    d.failure = RunError::Input; // two different models are unusable input
    r.Add(d, Factory<vtkAverageAttack>(), { MM_BIND(vtkAverageAttack, Weight) });
  }

  // Comparison metrics: two inputs.
  {
    auto d = Stage("surface-distance",
      "vtkSurfaceDistance",
      "Surface Distance",
      "Metro-style MRMS and Hausdorff distance of the distorted mesh (input 1) to the reference "
      "(input 0), in % of the reference's diagonal (point array SurfaceDistance)",
      { IntegerParam(
          "samples", "NumberOfSamples", 200000, 100, 100000000, "area-uniform samples per surface"),
        IntegerParam("seed", "Seed", 0, 0, kMaxSeed, "seed of the sampling") });
    d.inputs = { Port("Reference", "the reference (original) mesh"),
      Port("Distorted", "the distorted (e.g. watermarked) mesh") };
    r.Add(d,
      Factory<vtkSurfaceDistance>(),
      { MM_BIND(vtkSurfaceDistance, NumberOfSamples), MM_BIND(vtkSurfaceDistance, Seed) });
  }
  {
    auto d = Stage("msdm2",
      "vtkMSDM2",
      "MSDM2",
      "perceptual distance MSDM2 (Lavoue 2011) of the distorted mesh (input 1) to the reference "
      "(input 0)",
      { NumberParam("stabilising_constant",
        "StabilisingConstant",
        1,
        1e-9,
        1e9,
        "stabilising constant c on the scaled curvature") });
    d.inputs = { Port("Reference", "the reference (original) mesh"),
      Port("Distorted", "the distorted (e.g. watermarked) mesh") };
    r.Add(d, Factory<vtkMSDM2>(), { MM_BIND(vtkMSDM2, StabilisingConstant) });
  }
  return r;
}

const Registry& TheRegistry()
{
  static const Registry r = MakeRegistry();
  return r;
}
} // namespace

const StageEntry& FindStageEntry(const std::string& type, const std::string& at)
{
  const Registry& r = TheRegistry();
  auto it = r.Entries.find(type);
  if (it == r.Entries.end())
  {
    std::string known;
    for (const auto& t : r.Order)
      known += (known.empty() ? "" : ", ") + t;
    throw PipelineError(at + ": unknown stage type '" + type + "' (known: " + known + ")");
  }
  return it->second;
}
} // namespace detail

const std::vector<StageDescription>& StageDescriptions()
{
  static const std::vector<StageDescription> all = []
  {
    std::vector<StageDescription> v;
    const auto& r = detail::TheRegistry();
    for (const auto& t : r.Order)
      v.push_back(r.Entries.at(t).description);
    return v;
  }();
  return all;
}

const StageDescription& GetStageDescription(const std::string& type)
{
  return detail::FindStageEntry(type, "stage").description;
}

const ParamDescription* StageDescription::FindParam(const std::string& n) const
{
  for (const auto& p : params)
    if (p.name == n)
      return &p;
  return nullptr;
}

std::string StageParameterValue(vtkAlgorithm* stage,
  const std::string& type,
  const std::string& name)
{
  const detail::StageEntry& e = detail::FindStageEntry(type, "stage");
  auto b = e.bindings.find(name);
  const ParamDescription* d = e.description.FindParam(name);
  if (b == e.bindings.end() || !d)
    throw PipelineError("stage " + type + ": no parameter '" + name + "'");
  if (!b->second.get)
    throw PipelineError("stage " + type + ": parameter '" + name + "' is secret");
  return b->second.get(stage, *d);
}
} // namespace meshmark
