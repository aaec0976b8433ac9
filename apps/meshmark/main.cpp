// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark: embed, extract and inspect 3D mesh watermarks from the shell.
// Thin by design: parse, build a (shipped) pipeline, run, report.
#include "bench.h"
#include "calibration.h"
#include "cli_support.h"
#include "mesh_cleaning.h"
#include "payload_codec.h"
#include "pipeline.h"

#include "vtkAlgorithm.h"
#include "vtkMSDM2.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkMeshMarkOutputWindow.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkNormalBinExtract.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkSurfaceDistance.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

using namespace meshmark;

namespace
{
const char* kMethods = "cho-mean, cho-var, geodesic-mean, geodesic-var, normal-bins";

struct Common
{
  std::string input, output, inspect;
  bool json = false;
  bool quiet = false;
  int threads = 0;
  std::string keyFile, key;
};

struct MarkOptions
{
  std::string method;
  int bits = 64;
  bool ecc = false;
  double strength = 0;
  bool areaWeighted = false;
  bool equalArea = false;
  bool mergePoints = false;
  double targetMrms = 0; // embed: calibrate the strength to this MRMS (%)
  // normal-bins
  std::string record, avoidRecord, centres, optimiser;
  int bins = 0;
  double radius = 0, maxResidual = 0;
  bool stableBins = false, equalRegions = false, meanCost = false;
};

void AddCommon(CLI::App* c, Common& o, bool output)
{
  c->add_option("-i,--input", o.input, "input mesh file")->required();
  if (output)
    c->add_option("-o,--output", o.output, "output mesh file (.vtp, .ply, .obj, .stl, .off, .vtk)")
      ->required();
  c->add_flag("--json", o.json, "print one JSON object on stdout (progress and errors on stderr)");
  c->add_flag("-q,--quiet", o.quiet, "no progress output");
  c->add_option("--threads", o.threads, "worker threads (0 = all cores); output is the same")
    ->check(CLI::Range(0, 1024));
}

void AddKey(CLI::App* c, Common& o)
{
  c->add_option("--key-file",
    o.keyFile,
    "file whose bytes are the secret key (one trailing newline is stripped)");
  c->add_option("--key", o.key, "the key itself (visible to other users: prefer --key-file)");
}

void AddMark(CLI::App* c, MarkOptions& m)
{
  c->add_option("--method", m.method, std::string("watermarking method: ") + kMethods)
    ->required()
    ->check(
      CLI::IsMember({ "cho-mean", "cho-var", "geodesic-mean", "geodesic-var", "normal-bins" }));
  c->add_option("--bits",
     m.bits,
     "number of raw embedded bits N (default 64; normal-bins extract: the record's)")
    ->check(CLI::Range(1, 4096));
  c->add_flag("--ecc",
    m.ecc,
    "error correction: CRC-16 + rate-1/2 convolutional code; the payload has N/2-22 bits");
  c->add_option("--strength",
     m.strength,
     "method strength (default: cho-mean 0.02, cho-var 0.1, geodesic-mean 0.1, geodesic-var "
     "0.2; normal-bins: Delta_max 0.3)")
    ->check(CLI::Range(0.0, 1.0));
  c->add_flag("--area-weighted",
    m.areaWeighted,
    "Cho: surface centre and area-weighted statistics (must match at extraction); normal-bins: "
    "area-weighted centres of mass (kept in the record)");
  c->add_flag("--equal-area",
    m.equalArea,
    "geodesic: strips of equal area instead of equal width (must match at extraction)");
  c->add_option("--record",
    m.record,
    "normal-bins: the owner's record (written by embed, required by extract; it holds the bins "
    "and what registration needs, never the key, and is authenticated with the key)");
  c->add_flag("--merge-points",
    m.mergePoints,
    "merge coincident vertices when sanitizing (must match at extraction)");
}

void AddNormalBinsEmbed(CLI::App* c, MarkOptions& m)
{
  c->add_option("--bins", m.bins, "normal-bins: candidate bins n (default 100)")
    ->check(CLI::Range(1, 10000));
  c->add_option("--radius", m.radius, "normal-bins: bin radius in degrees (default 10)")
    ->check(CLI::Range(0.01, 90.0));
  c->add_option("--centres", m.centres, "normal-bins: spread (default), icosahedron or key")
    ->check(CLI::IsMember({ "spread", "icosahedron", "key" }));
  c->add_flag("--stable-bins",
    m.stableBins,
    "normal-bins: only bins likely to survive carry bits (enough faces, away from the border, "
    "smooth)");
  c->add_flag("--equal-regions",
    m.equalRegions,
    "normal-bins: turn each bin so its centre of mass lies on the y axis (equal 0 and 1 regions)");
  c->add_flag("--mean-cost",
    m.meanCost,
    "normal-bins: a position's cost is the mean over the vertex's faces, not the paper's maximum "
    "(a larger shift of the centres of mass for the same distortion)");
  c->add_option("--avoid-record",
    m.avoidRecord,
    "normal-bins: another mark's record; bins overlapping its bins are not used");
  c->add_option("--optimiser",
     m.optimiser,
     "normal-bins: nlopt algorithm (neldermead default, sbplx, cobyla, bobyqa, praxis)")
    ->check(CLI::IsMember({ "neldermead", "sbplx", "cobyla", "bobyqa", "praxis" }));
}

Variables MarkVariables(const Common& o, const MarkOptions& m, const std::string& key)
{
  Variables v{ { "input", o.input },
    { "method", m.method },
    { "key", key },
    { "bits", std::to_string(m.bits) },
    { "ecc", m.ecc ? "true" : "false" },
    { "merge_points", m.mergePoints ? "true" : "false" } };
  if (m.strength > 0)
    v["strength"] = std::to_string(m.strength);
  if (m.method.rfind("cho-", 0) == 0)
    v["area_weighted"] = m.areaWeighted ? "true" : "false";
  if (m.method.rfind("geodesic-", 0) == 0)
    v["equal_area"] = m.equalArea ? "true" : "false";
  if (m.method == "normal-bins")
  {
    if (m.record.empty())
      throw CliError(
        kExitUsage, "normal-bins needs --record FILE (written by embed, read by extract)");
    v["record"] = m.record;
    if (m.maxResidual > 0)
    {
      v["max_residual"] = std::to_string(m.maxResidual / 100);
      if (m.maxResidual >= 100)
        v["min_inliers"] = "0";
    }
  }
  else if (!m.record.empty())
    throw CliError(kExitUsage, "--record is for the normal-bins method");
  return v;
}

void Setup(const Common& o)
{
  vtkSMPTools::Initialize(o.threads);
}

void RunPipeline(Pipeline& p, const Common& o)
{
  try
  {
    p.Run(!o.quiet);
  }
  catch (const RunError& e)
  {
    const int code = e.kind == RunError::Input    ? kExitInput
                     : e.kind == RunError::Output ? kExitOutput
                                                  : kExitFailure;
    throw CliError(code, e.what());
  }
  if (!o.quiet)
    for (const auto& w : p.Warnings())
      std::cerr << "meshmark: warning: " << w << "\n";
}

Pipeline Build(const std::string& name, const Variables& v)
{
  try
  {
    return Pipeline(ShippedPipeline(name), v);
  }
  catch (const PipelineError& e)
  {
    throw CliError(kExitUsage, e.what());
  }
}

double Seconds(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Strength that puts the mark at (just under) an MRMS budget, each
// candidate measured with the same Metro-style distance as `compare`.
Calibration CalibrateToMrms(Pipeline& p, const Common& o, double target, double start, double upper)
{
  auto* embed = vtkMeshMarkEmbedFilter::SafeDownCast(p.Stage("embed"));
  vtkAlgorithm* clean = p.Stage("sanitize");
  auto measure = [&](double a)
  {
    embed->SetStrength(a);
    embed->Update();
    auto* marked = vtkPolyData::SafeDownCast(embed->GetOutputDataObject(0));
    if (!marked || marked->GetNumberOfPoints() == 0)
      RunPipeline(p, o); // reports the stage's error
    vtkNew<vtkSurfaceDistance> d;
    d->SetReferenceData(vtkPolyData::SafeDownCast(clean->GetOutputDataObject(0)));
    d->SetDistortedData(marked);
    d->Update();
    return d->GetMRMS();
  };
  try
  {
    Calibration c = CalibrateStrength(measure,
      target,
      start,
      1e-5,
      upper,
      12,
      [&](double a, double d)
      {
        if (!o.quiet)
          std::cerr << "calibrate: strength " << a << " -> MRMS " << d << " %\n";
      });
    // As the benchmark does: past what the method can carry (bits left
    // unreached by its own check), step down while that helps.
    const auto reduced = ReduceWhileUnreached(
      [&](double a)
      {
        embed->SetStrength(a);
        embed->Update();
        const int u = embed->GetUnreachedBits();
        if (!o.quiet && a != c.strength)
          std::cerr << "calibrate: strength " << a << " leaves " << u << " bits unreached\n";
        return u;
      },
      c.strength);
    if (reduced.first != c.strength)
    {
      c.strength = reduced.first;
      c.distortion = measure(c.strength);
    }
    embed->SetStrength(c.strength);
    // The trial runs' warnings (strips unreached at strengths not kept)
    // would mislead: the final run reports its own.
    p.ClearMessages();
    embed->Modified();
    return c;
  }
  catch (const std::runtime_error& e)
  {
    throw CliError(kExitFailure, e.what());
  }
}

int CmdEmbed(const Common& o,
  const MarkOptions& m,
  std::string payloadHex,
  const std::string& message)
{
  Setup(o);
  CheckOutputExtension(o.output);
  CheckOutputIsNotInput(o.input, o.output);
  if (!o.inspect.empty())
  {
    CheckOutputExtension(o.inspect);
    CheckOutputIsNotInput(o.input, o.inspect);
    if (o.inspect == o.output)
      throw CliError(kExitUsage, "--inspect and --output name the same file");
  }
  const std::string key = ResolveKey(o.keyFile, o.key);
  std::size_t payloadBits = static_cast<std::size_t>(m.bits);
  try
  {
    if (m.ecc)
      payloadBits = EccPayloadBits(payloadBits);
    if (!message.empty())
      payloadHex = BitsToHex(MessageToBits(message, payloadBits));
    if (payloadHex.empty())
      throw std::invalid_argument("give --payload HEX or --message TEXT");
    ParseHexBits(payloadHex, payloadBits); // validate before reading the mesh
  }
  catch (const std::invalid_argument& e)
  {
    throw CliError(kExitUsage, e.what());
  }
  if (m.strength > MaxStrength(m.method))
  {
    char most[32];
    std::snprintf(most, sizeof most, "%g", MaxStrength(m.method));
    throw CliError(kExitUsage,
      m.method == "normal-bins" ? std::string("--strength: normal-bins takes Delta_max in (0, 1]")
                                : "--strength: " + m.method + " takes a strength below " + most);
  }
  Variables v = MarkVariables(o, m, key);
  if (m.method == "normal-bins")
  {
    CheckOutputIsNotInput(o.input, m.record);
    if (m.record == o.output || m.record == o.inspect)
      throw CliError(kExitUsage, "--record must name a file of its own");
    v["area_weighted"] = m.areaWeighted ? "true" : "false";
    v["equal_regions"] = m.equalRegions ? "true" : "false";
    v["stable_bins"] = m.stableBins ? "true" : "false";
    v["mean_cost"] = m.meanCost ? "true" : "false";
    if (m.bins > 0)
      v["nb_bins"] = std::to_string(m.bins);
    if (m.radius > 0)
      v["radius"] = std::to_string(m.radius);
    if (!m.centres.empty())
      v["centres"] = m.centres;
    if (!m.optimiser.empty())
      v["optimiser"] = m.optimiser;
    if (!m.avoidRecord.empty())
      v["avoid_record"] = m.avoidRecord;
  }
  v["payload"] = payloadHex;
  v["output"] = o.output;
  if (!o.inspect.empty())
  {
    v["inspect"] = o.inspect;
    v["diagnostics"] = "true";
  }
  Pipeline p = Build("embed", v);
  const auto t0 = std::chrono::steady_clock::now();
  Calibration cal;
  if (m.targetMrms > 0)
    cal =
      CalibrateToMrms(p, o, m.targetMrms, DefaultStrength(m.method), CalibrationCeiling(m.method));
  RunPipeline(p, o);
  const double secs = Seconds(t0);
  auto* clean = vtkPolyData::SafeDownCast(p.Stage("sanitize")->GetOutputDataObject(0));
  auto* marked = vtkPolyData::SafeDownCast(p.Stage("embed")->GetOutputDataObject(0));
  const VertexDistortion d = MeasureVertexDistortion(clean, marked);
  nlohmann::json j = { { "method", m.method },
    { "input", o.input },
    { "output", o.output },
    { "bits", m.bits },
    { "payload", payloadHex },
    { "ecc", m.ecc },
    { "vertices", marked->GetNumberOfPoints() },
    { "faces", marked->GetNumberOfPolys() },
    { "vertex_rms_displacement_percent", d.rms_percent },
    { "vertex_max_displacement_percent", d.max_percent },
    { "seconds", secs },
    { "unreached_bits",
      static_cast<vtkMeshMarkEmbedFilter*>(p.Stage("embed"))->GetUnreachedBits() },
    { "version", MESHMARK_VERSION } };
  if (m.strength > 0)
    j["strength"] = m.strength;
  if (m.targetMrms > 0)
  {
    j["strength"] = cal.strength;
    j["target_mrms_percent"] = m.targetMrms;
    j["mrms_percent"] = cal.distortion;
    j["calibration_evaluations"] = cal.evaluations.size();
  }
  if (!o.inspect.empty())
    j["inspect"] = o.inspect;
  if (o.json)
    PrintJson(j);
  else
    std::cout << "embedded " << m.bits << " bits (" << m.method << ") into " << o.output << ": "
              << marked->GetNumberOfPoints() << " vertices, vertex displacement RMS "
              << d.rms_percent << " % / max " << d.max_percent
              << " % of the bounding-box diagonal, " << secs << " s\n";
  return kExitOk;
}

nlohmann::json ExtractResultJson(vtkMeshMarkExtractFilter* x, bool ecc, const std::string& expect)
{
  nlohmann::json j = { { "method", x->GetMethodName() },
    { "bits", x->GetBitsString() },
    { "soft", x->GetSoft() },
    { "payload", x->GetPayloadHex() },
    { "num_bits", x->GetNumberOfBits() },
    { "version", MESHMARK_VERSION } };
  if (ecc)
    j["decoded_ok"] = x->GetDecodedOk();
  if (!expect.empty())
  {
    const std::string bits = x->GetBitsString();
    // Expected raw bits: the payload (no ECC) or its encoding (ECC).
    Bits want;
    Bits got(bits.size());
    for (std::size_t i = 0; i < bits.size(); ++i)
      got[i] = bits[i] == '1';
    if (ecc)
    {
      // Compare the decoded payload; raw BER against the re-encoded payload.
      Bits payload = ParseHexBits(expect, EccPayloadBits(bits.size()));
      const std::uint16_t crc = Crc16(payload);
      for (int b = 15; b >= 0; --b)
        payload.push_back(static_cast<std::uint8_t>((crc >> b) & 1));
      want = ConvolutionalEncode(payload);
      want.resize(bits.size(), 0);
      j["payload_ok"] =
        x->GetPayloadHex() == BitsToHex(ParseHexBits(expect, EccPayloadBits(bits.size())));
    }
    else
      want = ParseHexBits(expect, bits.size());
    j["ber"] = BitErrorRate(want, got);
    j["correlation"] = BitCorrelation(want, got);
    j["expected_payload"] = expect;
  }
  return j;
}

// The number of bits a normal-bins record was written for (its "bits"), or
// `fallback` when the file cannot be read as one: the extraction stage then
// reports why.
int RecordBits(const std::string& record, int fallback)
{
  std::ifstream in(record);
  if (!in)
    return fallback;
  try
  {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.contains("bits") && j["bits"].is_number_unsigned())
    {
      const auto b = j["bits"].get<std::uint64_t>();
      if (b >= 1 && b <= 4096)
        return static_cast<int>(b);
    }
  }
  catch (const nlohmann::json::exception&)
  {
  }
  return fallback;
}

int CmdExtract(const Common& o, const MarkOptions& m, const std::string& expect)
{
  Setup(o);
  const std::string key = ResolveKey(o.keyFile, o.key);
  if (!expect.empty())
  {
    try
    {
      ParseHexBits(expect, m.ecc ? EccPayloadBits(m.bits) : static_cast<std::size_t>(m.bits));
    }
    catch (const std::invalid_argument& e)
    {
      throw CliError(kExitUsage, std::string("--expect: ") + e.what());
    }
  }
  else if (m.ecc)
    EccPayloadBits(static_cast<std::size_t>(m.bits));
  Variables v = MarkVariables(o, m, key);
  if (!o.inspect.empty())
    v["inspect"] = o.inspect;
  Pipeline p = Build("extract", v);
  RunPipeline(p, o);
  auto* x = vtkMeshMarkExtractFilter::SafeDownCast(p.Stage("extract"));
  nlohmann::json j = ExtractResultJson(x, m.ecc, expect);
  j["input"] = o.input;
  if (auto* nb = vtkNormalBinExtract::SafeDownCast(x))
    j["registration"] = { { "residual_percent", 100 * nb->GetRegistrationResidual() },
      { "inlier_fraction", nb->GetRegistrationInliers() },
      { "scale", nb->GetRegistrationScale() },
      { "matrix", nb->GetRegistrationMatrix() } };
  if (o.json)
    PrintJson(j);
  else
  {
    std::cout << "bits:    " << x->GetBitsString() << "\npayload: " << x->GetPayloadHex();
    if (m.ecc)
      std::cout << (x->GetDecodedOk() ? "  (decoded, CRC ok)" : "  (CRC FAILED: not decoded)");
    std::cout << "\n";
    if (j.contains("ber"))
      std::cout << "BER:     " << j["ber"].get<double>() << " against the expected payload "
                << expect << "\n";
  }
  return kExitOk;
}

int CmdInfo(const Common& o, bool mergePoints)
{
  Setup(o);
  Pipeline p =
    Build("info", { { "input", o.input }, { "merge_points", mergePoints ? "true" : "false" } });
  RunPipeline(p, o);
  auto* s = vtkMeshSanitize::SafeDownCast(p.Stage("sanitize"));
  nlohmann::json j = ReportToJson(s->GetInputReport());
  j["file"] = o.input;
  j["as_read"] = ReportToJson(s->GetInputReport());
  j["sanitized"] = ReportToJson(s->GetOutputReport());
  j["version"] = MESHMARK_VERSION;
  if (o.json)
    PrintJson(j);
  else
  {
    auto line = [](const char* label, const MeshReport& r)
    {
      std::cout << label << r.vertices << " vertices, " << r.faces << " faces (" << r.non_triangles
                << " not triangles), " << r.components << " component(s), "
                << (r.closed ? "closed" : "open") << "; boundary edges " << r.boundary_edges
                << ", non-manifold edges " << r.nonmanifold_edges << ", duplicate faces "
                << r.duplicate_faces << ", degenerate faces " << r.degenerate_faces
                << ", unreferenced vertices " << r.unreferenced_vertices << "\n";
    };
    std::cout << o.input << "\n";
    line("  as read:   ", s->GetInputReport());
    line("  sanitized: ", s->GetOutputReport());
  }
  return kExitOk;
}

int CmdRun(const Common& o, const std::string& file, const std::vector<std::string>& sets)
{
  Setup(o);
  nlohmann::json desc;
  try
  {
    std::ifstream in(file);
    if (!in)
      throw CliError(kExitInput, file + ": cannot open pipeline file");
    desc = nlohmann::json::parse(in);
  }
  catch (const nlohmann::json::exception& e)
  {
    throw CliError(kExitUsage, file + ": not valid JSON (" + e.what() + ")");
  }
  Variables v;
  for (const auto& s : sets)
  {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw CliError(kExitUsage, "--set expects NAME=VALUE, got '" + s + "'");
    v[s.substr(0, eq)] = s.substr(eq + 1);
  }
  if (!o.keyFile.empty() || !o.key.empty() || std::getenv("MESHMARK_KEY"))
    v["key"] = ResolveKey(o.keyFile, o.key);
  Pipeline p = [&]
  {
    try
    {
      return Pipeline(desc, v);
    }
    catch (const PipelineError& e)
    {
      throw CliError(kExitUsage, file + ": " + e.what());
    }
  }();
  RunPipeline(p, o);
  nlohmann::json j = {
    { "pipeline", p.Name() }, { "stages", p.StageIds() }, { "version", MESHMARK_VERSION }
  };
  nlohmann::json results = nlohmann::json::object();
  for (const auto& id : p.StageIds())
    if (auto* x = vtkMeshMarkExtractFilter::SafeDownCast(p.Stage(id)))
      results[id] = ExtractResultJson(x, x->GetErrorCorrection(), "");
  if (!results.empty())
    j["extracted"] = results;
  if (o.json)
    PrintJson(j);
  else
  {
    std::cout << "ran pipeline '" << p.Name() << "' (" << p.StageIds().size() << " stages)\n";
    for (auto it = results.begin(); it != results.end(); ++it)
      std::cout << it.key() << ": bits " << it.value()["bits"].get<std::string>() << " payload "
                << it.value()["payload"].get<std::string>() << "\n";
  }
  return kExitOk;
}

int CmdCompare(const Common& o,
  const std::string& reference,
  const std::string& distorted,
  int samples)
{
  Setup(o);
  auto load = [&](const std::string& file)
  {
    Pipeline p = Build("info", { { "input", file } });
    RunPipeline(p, o);
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    pd->ShallowCopy(p.Stage("sanitize")->GetOutputDataObject(0));
    return pd;
  };
  auto ref = load(reference);
  auto dis = load(distorted);
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(ref);
  d->SetDistortedData(dis);
  d->SetNumberOfSamples(samples);
  d->Update();
  vtkNew<vtkMSDM2> msdm;
  msdm->SetReferenceData(ref);
  msdm->SetDistortedData(dis);
  msdm->Update();
  nlohmann::json j = { { "reference", reference },
    { "distorted", distorted },
    { "msdm2", msdm->GetMSDM2() },
    { "msdm2_stabilising_constant", msdm->GetStabilisingConstant() },
    { "mrms_percent", d->GetMRMS() },
    { "hausdorff_percent", d->GetHausdorff() },
    { "rms_reference_to_distorted_percent", d->GetRmsReferenceToDistorted() },
    { "rms_distorted_to_reference_percent", d->GetRmsDistortedToReference() },
    { "max_reference_to_distorted_percent", d->GetMaxReferenceToDistorted() },
    { "max_distorted_to_reference_percent", d->GetMaxDistortedToReference() },
    { "reference_diagonal", d->GetDiagonal() },
    { "samples", samples },
    { "version", MESHMARK_VERSION } };
  if (o.json)
    PrintJson(j);
  else
    std::cout << "MRMS " << d->GetMRMS() << " %, Hausdorff " << d->GetHausdorff()
              << " % of the reference's bounding-box diagonal (" << samples
              << " samples per surface); MSDM2 " << msdm->GetMSDM2() << "\n";
  return kExitOk;
}

int CmdAttack(const Common& o, const std::vector<std::string>& specs, std::uint64_t seed, bool list)
{
  if (list)
  {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& a : AttackTable())
      j.push_back({ { "name", a.name }, { "unit", a.unit }, { "levels", a.levels } });
    if (o.json)
      PrintJson(j);
    else
      for (const auto& a : AttackTable())
        std::cout << a.name << "  unit: " << a.unit << "  levels: " << a.levels << "\n";
    return kExitOk;
  }
  if (o.input.empty() || o.output.empty() || specs.empty())
    throw CliError(kExitUsage, "attack needs NAME[:LEVEL] ..., -i IN and -o OUT (or --list)");
  Setup(o);
  CheckOutputExtension(o.output);
  CheckOutputIsNotInput(o.input, o.output);
  nlohmann::json stages = nlohmann::json::array();
  stages.push_back(
    { { "id", "reader" }, { "type", "read" }, { "params", { { "file", o.input } } } });
  stages.push_back({ { "id", "sanitize" }, { "type", "sanitize" } });
  int n = 0;
  for (const auto& spec : specs)
  {
    const auto colon = spec.find(':');
    const std::string name = spec.substr(0, colon);
    const std::string level = colon == std::string::npos ? "" : spec.substr(colon + 1);
    const AttackSpec* a = FindAttack(name);
    if (!a)
      throw CliError(kExitUsage, "unknown attack '" + name + "' (see meshmark attack --list)");
    nlohmann::json params = nlohmann::json::object();
    for (const auto& kv : AttackParams(*a, level, seed + static_cast<std::uint64_t>(n)))
      params[kv.first] = kv.second;
    stages.push_back({ { "id", "attack" + std::to_string(++n) + "-" + name },
      { "type", a->stage },
      { "params", params } });
  }
  stages.push_back(
    { { "id", "writer" }, { "type", "write" }, { "params", { { "file", o.output } } } });
  Pipeline p = [&]
  {
    try
    {
      return Pipeline({ { "name", "attack" }, { "stages", stages } }, {});
    }
    catch (const PipelineError& e)
    {
      throw CliError(kExitUsage, e.what());
    }
  }();
  RunPipeline(p, o);
  if (o.json)
    PrintJson({ { "input", o.input },
      { "output", o.output },
      { "attacks", specs },
      { "seed", seed },
      { "version", MESHMARK_VERSION } });
  else if (!o.quiet)
    std::cerr << "attacked " << o.input << " -> " << o.output << "\n";
  return kExitOk;
}
} // namespace

int main(int argc, char** argv)
{
  vtkMeshMarkOutputWindow::Install();
  CLI::App app{ "meshmark " MESHMARK_VERSION
                ": robust invisible watermarks in the geometry of 3D triangle meshes" };
  app.require_subcommand(1);
  app.set_version_flag("--version", MESHMARK_VERSION);
  app.footer("Exit codes: 0 ok, 1 processing failure, 2 usage error, 3 bad input, 4 output not "
             "written.\nKeys: --key-file FILE or MESHMARK_KEY.");

  Common o;
  MarkOptions m;
  std::string payload, message, expect, pipelineFile;
  std::vector<std::string> sets, attackSpecs;
  std::uint64_t seed = 0;
  bool list = false, mergePoints = false;

  auto* embed = app.add_subcommand("embed", "embed a payload into a mesh");
  AddCommon(embed, o, true);
  AddKey(embed, o);
  AddMark(embed, m);
  AddNormalBinsEmbed(embed, m);
  auto* pay = embed->add_option("--payload",
    payload,
    "payload in hex, most significant bit of the first digit first (N bits, or N/2-22 with --ecc)");
  embed
    ->add_option("--message",
      message,
      "payload as text: its UTF-8 bytes, 8 bits each, MSB first, zero-padded to the payload size")
    ->excludes(pay);
  embed
    ->add_option("--target-mrms",
      m.targetMrms,
      "calibrate the strength so that the MRMS (Metro-style, % of the bbox diagonal) is just "
      "under this budget, e.g. 0.02 (the benchmark's geometric operating point)")
    ->check(CLI::Range(1e-6, 10.0));
  embed->add_option("--inspect",
    o.inspect,
    "also write a diagnostics mesh (BinId, Displacement, DisplacementMagnitude; never the key)");

  auto* extract = app.add_subcommand("extract", "extract a payload blindly (needs the key and N)");
  AddCommon(extract, o, false);
  AddKey(extract, o);
  AddMark(extract, m);
  extract->add_option("--expect", expect, "the payload (hex) that was embedded: reports the BER");
  extract
    ->add_option("--max-residual",
      m.maxResidual,
      "normal-bins: largest registration residual (RMS, % of the diagonal) of a copy still read "
      "(default 1; 100 reads any copy, also with few reference points on its surface)")
    ->check(CLI::Range(1e-6, 100.0));
  extract->add_option("--inspect", o.inspect, "also write the mesh with the BinId array used");

  auto* info = app.add_subcommand("info", "report a mesh's topology as read and after sanitizing");
  AddCommon(info, o, false);
  info->add_flag("--merge-points", mergePoints, "merge coincident vertices when sanitizing");

  auto* run = app.add_subcommand("run", "run a pipeline described in JSON");
  run->add_option("pipeline", pipelineFile, "pipeline description (JSON)")->required();
  run->add_option("--set", sets, "set a pipeline variable: NAME=VALUE (repeatable)");
  run->add_flag("--json", o.json, "print one JSON object on stdout");
  run->add_flag("-q,--quiet", o.quiet, "no progress output");
  run->add_option("--threads", o.threads, "worker threads (0 = all cores)");
  AddKey(run, o);

  auto* attack = app.add_subcommand("attack", "apply benchmark attacks in order: NAME[:LEVEL] ...");
  attack->add_option("attacks", attackSpecs, "attacks, e.g. noise:0.3 similarity reorder");
  attack->add_option("-i,--input", o.input, "input mesh file");
  attack->add_option("-o,--output", o.output, "output mesh file");
  attack->add_option("--seed", seed, "seed of the attacks' randomness (default 0)");
  attack->add_flag("--list", list, "list the attacks, their units and the protocol's levels");
  attack->add_flag("--json", o.json, "print JSON on stdout");
  attack->add_flag("-q,--quiet", o.quiet, "no progress output");

  std::string compareRef, compareDis;
  int samples = 200000;
  auto* compare = app.add_subcommand(
    "compare", "distortion of a mesh against a reference: MRMS and Hausdorff (Metro-style)");
  compare->add_option("reference", compareRef, "the reference (original) mesh")->required();
  compare->add_option("distorted", compareDis, "the distorted (e.g. watermarked) mesh")->required();
  compare->add_option("--samples", samples, "area-uniform samples per surface (default 200000)")
    ->check(CLI::Range(100, 100000000));
  compare->add_flag("--json", o.json, "print one JSON object on stdout");
  compare->add_flag("-q,--quiet", o.quiet, "no progress output");
  compare->add_option("--threads", o.threads, "worker threads (0 = all cores)");

  BenchOptions bench;
  auto* benchCmd = app.add_subcommand("bench",
    "run the benchmark: methods x meshes x operating points x trials x attacks (resumable)");
  benchCmd->add_option("config", bench.config, "benchmark configuration (JSON)")->required();
  benchCmd->add_option("--out", bench.out, "output folder (cells/, results.*, report.md, plots/)")
    ->required();
  benchCmd->add_option("--jobs", bench.jobs, "parallel jobs (default: one per core)")
    ->check(CLI::Range(0, 256));
  benchCmd->add_flag("--json", bench.json, "print a JSON summary on stdout");
  benchCmd->add_flag("-q,--quiet", bench.quiet, "no progress output");

  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    const int r = app.exit(e);
    return r == 0 ? kExitOk : kExitUsage;
  }

  try
  {
    if (*embed)
      return CmdEmbed(o, m, payload, message);
    if (*extract)
    {
      // normal-bins: N defaults to the record's.
      if (m.method == "normal-bins" && extract->count("--bits") == 0 && !m.record.empty())
        m.bits = RecordBits(m.record, m.bits);
      return CmdExtract(o, m, expect);
    }
    if (*info)
      return CmdInfo(o, mergePoints);
    if (*run)
      return CmdRun(o, pipelineFile, sets);
    if (*attack)
      return CmdAttack(o, attackSpecs, seed, list);
    if (*compare)
      return CmdCompare(o, compareRef, compareDis, samples);
    if (*benchCmd)
      return RunBench(bench);
  }
  catch (const CliError& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return e.code;
  }
  catch (const std::invalid_argument& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return kExitUsage;
  }
  catch (const std::exception& e)
  {
    std::cerr << "meshmark: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitUsage;
}
