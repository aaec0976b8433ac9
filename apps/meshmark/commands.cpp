// SPDX-License-Identifier: GPL-3.0-or-later
// The subcommands of meshmark (commands.h): build a (shipped) pipeline, run, report.
#include "commands.h"

#include "attack_protocol.h"
#include "batch_cli.h"
#include "bench.h"
#include "calibration.h"
#include "cli_support.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "evaluation_error.h"
#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/mesh_readers.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "mesh/mesh_cleaning.h"
#include "null_trials.h"
#include "paraview_xml.h"
#include "pipeline.h"
#include "render.h"
#include "trial_support.h"

#include "vtkAlgorithm.h"
#include "vtkMSDM2.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkMeshMarkOutputWindow.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkSurfaceDistance.h"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <unistd.h>

namespace meshmark::cli
{
// The methods' names, for the --method checks.
std::vector<std::string> MethodNameList()
{
  std::vector<std::string> v;
  for (const auto& d : Methods())
    v.push_back(d.name);
  return v;
}

bool Applies(const MethodParam& p, ParamUse use)
{
  return p.use == ParamUse::Both || p.use == use;
}

std::string DefaultText(const ParamDescription& p)
{
  std::string s;
  if (!p.default_value.empty() && p.type != ParamType::Boolean)
    s += "default " + p.default_value;
  if (!p.DomainText().empty() && p.type != ParamType::Boolean)
    s += (s.empty() ? "" : "; ") + p.DomainText();
  return s.empty() ? "" : " (" + s + ")";
}

// The chosen method's options as one JSON object (the pipelines' "options"),
// every value checked by its description. Throws CliError (usage).
nlohmann::json MethodOptionsJson(const MarkOptions& m)
{
  const MethodDescription& d = m.Method();
  nlohmann::json j = nlohmann::json::object();
  auto put = [&](const ParamDescription& p, const std::string& value)
  {
    std::string v;
    try
    {
      v = p.Check(value);
    }
    catch (const std::invalid_argument& e)
    {
      std::string why = e.what(); // "name: ..." names the parameter: say the flag instead
      if (why.compare(0, p.name.size() + 2, p.name + ": ") == 0)
        why = why.substr(p.name.size() + 2);
      throw CliError(kExitUsage, p.Flag() + ": " + why);
    }
    switch (p.type)
    {
      case ParamType::Boolean:
        j[p.name] = v == "true";
        break;
      case ParamType::Integer:
        j[p.name] = ParseInteger(v);
        break;
      case ParamType::Number:
        j[p.name] = ParseNumber(v);
        break;
      default:
        j[p.name] = v;
    }
  };
  if (m.BitsGiven() || d.blind || m.use == ParamUse::Embed)
    j["bits"] = m.bits;
  j["ecc"] = m.ecc;
  if (m.StrengthGiven())
    put(d.StrengthParam(m.use), m.strength);
  std::string accepted;
  for (const auto& p : d.params)
    if (Applies(p, m.use))
      accepted += (accepted.empty() ? "" : ", ") + p.param.Flag();
  for (const auto& kv : m.option)
  {
    if (!m.Given(kv.first))
      continue;
    const MethodParam* p = d.FindParam(kv.first);
    if (!p || !Applies(*p, m.use))
      throw CliError(kExitUsage,
        kv.second->get_name() + " is not an option of " + d.name +
          (m.use == ParamUse::Embed ? " embedding" : " extraction") +
          " (its options: " + (accepted.empty() ? "none" : accepted) + ")");
    put(p->param, m.Value(kv.first));
  }
  for (const auto& p : d.params)
    if (Applies(p, m.use) && p.param.required && !j.contains(p.param.name))
      throw CliError(kExitUsage, d.name + " needs " + p.param.Flag() + " FILE: " + p.param.help);
  return j;
}

Variables MarkVariables(const Common& o, const MarkOptions& m, const std::string& key)
{
  return { { "input", o.input },
    { "method", m.method },
    { "key", key },
    { "merge_points", m.mergePoints ? "true" : "false" },
    { "options", JsonText(MethodOptionsJson(m)) } };
}

void Setup(const Common& o)
{
  vtkSMPTools::Initialize(o.threads);
}

CliError ToCliError(const RunError& e)
{
  const int code = e.kind == RunError::Input    ? kExitInput
                   : e.kind == RunError::Output ? kExitOutput
                                                : kExitFailure;
  return CliError(code, e.what());
}

void RunPipeline(Pipeline& p, const Common& o)
{
  try
  {
    p.Run(!o.quiet);
  }
  catch (const RunError& e)
  {
    throw ToCliError(e);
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

// The strength that puts the mark just under an MRMS budget (the
// evaluation library's calibration, as the bench and batch run it).
Calibration CalibrateToMrms(Pipeline& p, const Common& o, double target)
{
  try
  {
    return CalibratePipelineToMrms(p,
      target,
      [&](const std::string& line)
      {
        if (!o.quiet)
          std::cerr << "calibrate: " << line << "\n";
      });
  }
  catch (const RunError& e)
  {
    throw ToCliError(e);
  }
  catch (const std::runtime_error& e)
  {
    throw CliError(kExitFailure, e.what());
  }
}

// Each stage's own wall time in the last run, for --json ("stage_seconds"):
// where the time of a large mesh goes (read, sanitize, embed, write).
nlohmann::json StageSecondsJson(const Pipeline& p)
{
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [id, secs] : p.StageSeconds())
    j[id] = secs;
  return j;
}

int CmdEmbed(const Common& o,
  const MarkOptions& m,
  std::string payloadHex,
  const std::string& message)
{
  Setup(o);
  CheckOutputExtension(o.output);
  DeclareInputFile(o.input, "the input mesh");
  DeclareKeyFile(o.keyFile);
  CheckOutputFile(o.output, "the output");
  if (!o.inspect.empty())
  {
    CheckOutputExtension(o.inspect);
    CheckOutputFile(o.inspect, "--inspect");
  }
  // CLI11's range check lets NaN through (every comparison with it fails).
  if (std::isnan(m.targetMrms))
    throw CliError(kExitUsage, "--target-mrms: 'nan' is not a number in [1e-06, 10]");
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
  Variables v = MarkVariables(o, m, key);
  if (m.Given("record"))
    CheckOutputFile(m.Value("record"), "the record");
  v["payload"] = payloadHex;
  v["output"] = o.output;
  if (!o.inspect.empty())
  {
    v["inspect"] = o.inspect;
    v["diagnostics"] = "true";
  }
  Pipeline p = Build(m.keepStructure ? "embed-copy" : "embed", v);
  const auto t0 = std::chrono::steady_clock::now();
  Calibration cal;
  if (m.targetMrms > 0)
    cal = CalibrateToMrms(p, o, m.targetMrms);
  RunPipeline(p, o);
  const double secs = Seconds(t0);
  auto* clean = vtkPolyData::SafeDownCast(p.Stage("sanitize")->GetOutputDataObject(0));
  auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(p.Stage("embed"));
  auto* marked = vtkPolyData::SafeDownCast(e->GetOutputDataObject(0));
  const VertexDistortion d = MeasureVertexDistortion(clean, marked);
  nlohmann::json j = { { "method", m.method },
    { "input", o.input },
    { "output", o.output },
    { "bits", m.bits },
    { "payload", payloadHex },
    { "ecc", m.ecc },
    { "strength", e->GetStrengthUsed() },
    { "vertices", marked->GetNumberOfPoints() },
    { "faces", marked->GetNumberOfPolys() },
    { "vertex_rms_displacement_percent", d.rms_percent },
    { "vertex_max_displacement_percent", d.max_percent },
    { "seconds", secs },
    { "stage_seconds", StageSecondsJson(p) },
    { "unreached_bits", e->GetUnreachedBits() },
    { "coincident_vertices", d.coincident_vertices },
    { "seams_opened", d.seams_opened },
    { "seam_gap_max_percent", d.seam_gap_max_percent },
    { "keep_structure", m.keepStructure },
    { "version", MESHMARK_VERSION } };
  if (m.targetMrms > 0)
  {
    j["target_mrms_percent"] = m.targetMrms;
    j["mrms_percent"] = cal.distortion;
    j["calibration_evaluations"] = cal.evaluations.size();
  }
  if (!o.inspect.empty())
    j["inspect"] = o.inspect;
  // Warnings go to stderr whatever --quiet says: the copy was written, but
  // these bits will not read back.
  if (e->GetUnreachedBits() > 0)
    std::cerr << "meshmark: warning: " << e->GetUnreachedBits() << " of " << m.bits
              << " bits did not reach their target and will read as noise (a mesh too small "
                 "for this many bits? try fewer --bits)\n";
  if (d.seams_opened > 0)
    std::cerr << "meshmark: warning: "
              << trials::OpenedSeamsText(d.seams_opened, d.seam_gap_max_percent)
              << "; --merge-points --keep-structure marks the welded surface and keeps the "
                 "file's structure\n";
  if (o.json)
    PrintJson(j);
  else
    std::cout << "embedded " << m.bits << " bits (" << m.method << ", strength "
              << e->GetStrengthUsed() << ") into " << o.output << ": "
              << marked->GetNumberOfPoints() << " vertices, vertex displacement RMS "
              << d.rms_percent << " % / max " << d.max_percent
              << " % of the bounding-box diagonal, " << secs << " s\n";
  return kExitOk;
}

// An extraction's results, all from the filter.
nlohmann::json ExtractResultJson(vtkMeshMarkExtractFilter* x)
{
  nlohmann::json j = { { "method", x->GetMethodName() },
    { "bits", x->GetBitsString() },
    { "soft", x->GetSoft() },
    { "payload", x->GetPayloadHex() },
    { "num_bits", x->GetNumberOfBitsRead() },
    { "strength", x->GetStrengthUsed() },
    { "version", MESHMARK_VERSION } };
  if (x->GetErrorCorrection())
    j["decoded_ok"] = x->GetDecodedOk();
  j["message"] = x->GetHasMessage() ? nlohmann::json(x->GetMessage()) : nlohmann::json(nullptr);
  j["p_value"] = x->GetPValue();
  j["detected"] = x->GetDetected();
  j["false_alarm"] = x->GetFalseAlarm();
  j["detection_test"] = x->GetDetectionTest();
  j["agreeing_bits"] = x->GetAgreeingBits();
  if (x->GetCompared())
  {
    j["ber"] = x->GetBitErrorRate();
    j["correlation"] = x->GetCorrelation();
    j["expected_payload"] = x->GetExpectedPayloadHex();
    if (x->GetErrorCorrection())
      j["payload_ok"] = x->GetPayloadOk();
  }
  if (x->GetRegistered())
  {
    nlohmann::json& r = j["registration"];
    r = { { "residual_percent", 100 * x->GetRegistrationResidual() },
      { "inlier_fraction", x->GetRegistrationInliers() },
      { "scale", x->GetRegistrationScale() },
      { "matrix", x->GetRegistrationMatrix() } };
    for (const auto& e : x->GetExtraResults())
      r[e.json] =
        e.integer ? nlohmann::json(static_cast<long long>(e.value)) : nlohmann::json(e.value);
  }
  return j;
}

int CmdExtract(const Common& o,
  const MarkOptions& m,
  const std::string& expectHex,
  const std::string& expectMessage,
  const std::string& falseAlarm)
{
  Setup(o);
  const std::string key = ResolveKey(o.keyFile, o.key);
  const bool bitsKnown = m.Method().blind || m.BitsGiven();
  std::string expect = expectHex;
  try
  {
    if (!expectMessage.empty())
    {
      if (!bitsKnown)
        throw std::invalid_argument(
          "give --bits N with --expect-message (N is the record's otherwise, unknown before "
          "reading it)");
      const std::size_t nb = m.ecc ? EccPayloadBits(m.bits) : static_cast<std::size_t>(m.bits);
      expect = BitsToHex(MessageToBits(expectMessage, nb));
    }
    if (!expect.empty() && bitsKnown)
      ParseHexBits(expect, m.ecc ? EccPayloadBits(m.bits) : static_cast<std::size_t>(m.bits));
    else if (m.ecc && bitsKnown)
      EccPayloadBits(static_cast<std::size_t>(m.bits));
  }
  catch (const std::invalid_argument& e)
  {
    throw CliError(kExitUsage,
      std::string(!expectMessage.empty() ? "--expect-message: "
                                         : (expect.empty() ? "--bits: " : "--expect: ")) +
        e.what());
  }
  Variables v = MarkVariables(o, m, key);
  if (!expect.empty())
    v["expect"] = expect;
  if (!falseAlarm.empty())
    v["false_alarm"] = falseAlarm;
  DeclareInputFile(o.input, "the input mesh");
  DeclareKeyFile(o.keyFile);
  if (m.Given("record"))
    DeclareInputFile(m.Value("record"), "the owner's record");
  if (!o.inspect.empty())
  {
    v["inspect"] = o.inspect;
    CheckOutputFile(o.inspect, "--inspect");
  }
  Pipeline p = Build("extract", v);
  RunPipeline(p, o);
  auto* x = vtkMeshMarkExtractFilter::SafeDownCast(p.Stage("extract"));
  nlohmann::json j = ExtractResultJson(x);
  j["input"] = o.input;
  j["stage_seconds"] = StageSecondsJson(p);
  if (o.json)
    PrintJson(j);
  else
  {
    std::cout << "bits:    " << x->GetBitsString() << "\npayload: " << x->GetPayloadHex();
    if (m.ecc)
      std::cout << (x->GetDecodedOk() ? "  (decoded, CRC ok)" : "  (CRC FAILED: not decoded)");
    std::cout << "\n";
    if (x->GetHasMessage())
      std::cout << "message: " << nlohmann::json(x->GetMessage()).dump() << "\n";
    if (x->GetCompared())
      std::cout << "BER:     " << x->GetBitErrorRate() << " against the expected payload " << expect
                << "\n";
    if (x->GetDetectionTest() == "none")
      std::cout << "mark:    undecided (give --expect PAYLOAD, or embed and extract with --ecc, "
                   "for a detection decision)\n";
    else
      std::cout << "mark:    " << (x->GetDetected() ? "DETECTED" : "not detected") << ", p-value "
                << x->GetPValue() << " (false alarm " << x->GetFalseAlarm() << ", "
                << x->GetDetectionTest() << " test, " << x->GetAgreeingBits() << " of "
                << x->GetNumberOfBitsRead() << " bits agree)\n";
  }
  return kExitOk;
}

nlohmann::json ParamJson(const ParamDescription& p)
{
  nlohmann::json j = { { "name", p.name },
    { "flag", p.Flag() },
    { "type", ParamTypeName(p.type) },
    { "help", p.help },
    { "property", p.property },
    { "required", p.required } };
  if (!p.default_value.empty())
    j["default"] = p.default_value;
  if (p.type == ParamType::Integer || p.type == ParamType::Number)
  {
    if (std::isfinite(p.min))
      j["min"] = p.min;
    if (std::isfinite(p.max))
      j["max"] = p.max;
    j["min_open"] = p.min_open;
    j["max_open"] = p.max_open;
  }
  if (p.type == ParamType::Choice)
    j["choices"] = p.choices;
  if (!p.DomainText().empty())
    j["domain"] = p.DomainText();
  return j;
}

int CmdMethods(bool json)
{
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : Methods())
  {
    auto params = [&](ParamUse use)
    {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& p : d.StageParams(use))
        a.push_back(ParamJson(p));
      return a;
    };
    list.push_back({ { "name", d.name },
      { "title", d.title },
      { "reference", d.reference },
      { "blind", d.blind },
      { "needs_record", !d.blind },
      { "strength",
        { { "meaning", d.strength_meaning },
          { "default", d.default_strength },
          { "max", d.max_strength },
          { "calibration_ceiling", d.calibration_ceiling } } },
      { "embed_stage", d.EmbedStage() },
      { "extract_stage", d.ExtractStage() },
      { "embed_class", d.embed_class },
      { "extract_class", d.extract_class },
      { "embed_parameters", params(ParamUse::Embed) },
      { "extract_parameters", params(ParamUse::Extract) } });
  }
  if (json)
    PrintJson({ { "methods", list }, { "version", MESHMARK_VERSION } });
  else
    for (const auto& d : Methods())
    {
      std::cout << d.name << (d.blind ? " (blind)" : " (private: needs the owner's record)")
                << "\n  " << d.title << "\n  strength: " << d.strength_meaning << "; default "
                << NumberText(d.default_strength) << ", at most " << NumberText(d.max_strength)
                << ", calibrated up to " << NumberText(d.calibration_ceiling) << "\n";
      for (const auto& p : d.params)
        std::cout << "  " << p.param.Flag()
                  << (p.use == ParamUse::Embed      ? " (embed)"
                       : p.use == ParamUse::Extract ? " (extract)"
                                                    : "")
                  << ": " << p.param.help << DefaultText(p.param) << "\n";
    }
  return kExitOk;
}

int CmdStages(bool json, bool xml)
{
  if (xml)
  {
    std::cout << ParaViewServerManagerXml();
    return kExitOk;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : StageDescriptions())
  {
    nlohmann::json params = nlohmann::json::array(), in = nlohmann::json::array(),
                   out = nlohmann::json::array(), fixed = nlohmann::json::object();
    for (const auto& p : s.params)
      params.push_back(ParamJson(p));
    for (const auto& port : s.inputs)
      in.push_back({ { "name", port.name }, { "help", port.help }, { "optional", port.optional } });
    for (const auto& port : s.outputs)
      out.push_back({ { "name", port.name }, { "help", port.help } });
    for (const auto& f : s.fixed)
      fixed[f.first] = f.second;
    nlohmann::json j = { { "type", s.type },
      { "vtk_class", s.vtk_class },
      { "label", s.label },
      { "help", s.help },
      { "inputs", in },
      { "outputs", out },
      { "params", params },
      { "fixed", fixed } };
    if (!s.method.empty())
      j["method"] = s.method;
    list.push_back(j);
  }
  if (json)
    PrintJson({ { "stages", list }, { "version", MESHMARK_VERSION } });
  else
    for (const auto& s : StageDescriptions())
    {
      std::cout << s.type << " (" << s.vtk_class << ", " << s.inputs.size() << " in, "
                << s.outputs.size() << " out): " << s.help << "\n";
      for (const auto& p : s.params)
        std::cout << "  " << p.name << " [" << ParamTypeName(p.type) << "]"
                  << (p.required ? " required" : "") << ": " << p.help << DefaultText(p) << "\n";
    }
  return kExitOk;
}

int CmdInfo(const Common& o, bool mergePoints)
{
  Setup(o);
  Pipeline p =
    Build("info", { { "input", o.input }, { "merge_points", mergePoints ? "true" : "false" } });
  auto* s = vtkMeshSanitize::SafeDownCast(p.Stage("sanitize"));
  s->ComputeReportsOn();
  RunPipeline(p, o);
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
                << ", unreferenced vertices " << r.unreferenced_vertices << ", coincident vertices "
                << r.coincident_vertices << "\n";
    };
    std::cout << o.input << "\n";
    line("  as read:   ", s->GetInputReport());
    line("  sanitized: ", s->GetOutputReport());
  }
  return kExitOk;
}

namespace
{
// A pipeline file is a few kilobytes; 16 MiB is far beyond any.
constexpr std::uint64_t kMaxPipelineFileBytes = std::uint64_t(16) << 20;
} // namespace

int CmdRun(const Common& o, const std::string& file, const std::vector<std::string>& sets)
{
  Setup(o);
  std::string text;
  try
  {
    text = ReadFileBytes(file, kMaxPipelineFileBytes);
  }
  catch (const InputError& e)
  {
    throw CliError(kExitInput, std::string(e.what()) + " (the pipeline file)");
  }
  std::string why;
  const nlohmann::json desc = ParseJsonBounded(text, kMaxJsonDepth, &why);
  if (desc.is_discarded())
    throw CliError(kExitUsage, file + ": not valid JSON (" + why + ")");
  DeclareInputFile(file, "the pipeline file");
  DeclareKeyFile(o.keyFile);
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
    catch (const RunError& e)
    {
      throw CliError(kExitInput, file + ": " + e.what());
    }
  }();
  RunPipeline(p, o);
  nlohmann::json j = { { "pipeline", p.Name() },
    { "stages", p.StageIds() },
    { "stage_seconds", StageSecondsJson(p) },
    { "version", MESHMARK_VERSION } };
  nlohmann::json results = nlohmann::json::object();
  for (const auto& id : p.StageIds())
    if (auto* x = vtkMeshMarkExtractFilter::SafeDownCast(p.Stage(id)))
      results[id] = ExtractResultJson(x);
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
  // A non-finite measure is a failure, never a result.
  for (double v : { msdm->GetMSDM2(),
         d->GetMRMS(),
         d->GetHausdorff(),
         d->GetRmsReferenceToDistorted(),
         d->GetRmsDistortedToReference(),
         d->GetDiagonal() })
    if (!std::isfinite(v))
      throw CliError(kExitFailure,
        "the distortion of " + distorted + " against " + reference +
          " is not a finite number (a failed measurement, or empty or degenerate meshes)");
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

int CmdAttack(const Common& o,
  const std::vector<std::string>& specs,
  std::uint64_t seed,
  bool list,
  const std::string& with)
{
  if (list)
  {
    nlohmann::json j = nlohmann::json::array();
    for (const auto* table : { &AttackTable(), &CollusionAttacks() })
      for (const auto& a : *table)
      {
        const bool two = AttackTakesSecondCopy(a);
        j.push_back({ { "name", a.name },
          { "unit", std::string(a.unit) + (two ? " (the other copy: --with FILE)" : "") },
          { "levels", a.levels } });
        if (!o.json)
          std::cout << a.name << "  unit: " << j.back()["unit"].get<std::string>()
                    << "  levels: " << a.levels << "\n";
      }
    if (o.json)
      PrintJson(j);
    return kExitOk;
  }
  if (o.input.empty() || o.output.empty() || specs.empty())
    throw CliError(kExitUsage, "attack needs NAME[:LEVEL] ..., -i IN and -o OUT (or --list)");
  Setup(o);
  CheckOutputExtension(o.output);
  DeclareInputFile(o.input, "the input mesh");
  DeclareInputFile(with, "the other copy (--with)");
  CheckOutputFile(o.output, "the output");
  nlohmann::json stages = nlohmann::json::array();
  if (!with.empty()) // the other copy of a collusion (average), read first
  {
    stages.push_back(
      { { "id", "with-reader" }, { "type", "read" }, { "params", { { "file", with } } } });
    stages.push_back({ { "id", "with-sanitize" }, { "type", "sanitize" } });
  }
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
    for (const auto& kv : AttackParamsOrDefault(*a, level, seed + static_cast<std::uint64_t>(n)))
      params[kv.first] = kv.second;
    nlohmann::json stage = { { "id", "attack" + std::to_string(++n) + "-" + name },
      { "type", a->stage },
      { "params", params } };
    if (AttackTakesSecondCopy(*a))
    {
      // Collusion: the chain so far with the other copy (--with).
      if (with.empty())
        throw CliError(kExitUsage, name + " needs the other copy: --with FILE");
      stage["input"] = { stages.back()["id"], "with-sanitize" };
    }
    stages.push_back(stage);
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
} // namespace meshmark::cli
