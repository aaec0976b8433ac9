// SPDX-License-Identifier: GPL-3.0-or-later
#include "cmd_support.h"

#include "formats/text.h"

#include "vtkMeshMarkExtractFilter.h"
#include "vtkSMPTools.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>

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

void AddMark(CLI::App* c, MarkOptions& m, ParamUse use)
{
  m.use = use;
  c->add_option("--method", m.method, "watermarking method: " + MethodNames())
    ->required()
    ->check(CLI::IsMember(MethodNameList()));
  m.bitsOption = c->add_option("--bits",
                    m.bits,
                    use == ParamUse::Embed
                      ? "number of raw embedded bits N (default 64)"
                      : "number of raw embedded bits N (default 64; normal-bins: the record's)")
                   ->check(CLI::Range(1, 4096));
  c->add_flag("--ecc",
    m.ecc,
    "error correction: CRC-16 + rate-1/2 convolutional code; the payload has N/2-22 bits");
  std::string strengthHelp = use == ParamUse::Embed
                               ? "the method's strength; default and largest:"
                               : "the strength used at embedding (scales the soft values only); "
                                 "default:";
  for (const auto& d : Methods())
    strengthHelp += " " + d.name + " " + NumberText(d.default_strength) +
                    (use == ParamUse::Embed ? " (<= " + NumberText(d.max_strength) + ")" : "") +
                    (d.blind || use == ParamUse::Embed ? "" : " (the record's)") + ",";
  strengthHelp.pop_back();
  m.strengthOption = c->add_option("--strength", m.strength, strengthHelp)->type_name("NUMBER");
  c->add_flag("--merge-points",
    m.mergePoints,
    "merge coincident vertices when sanitizing (must match at extraction)");
  // Each method parameter once, with the methods that take it.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::pair<const MethodDescription*, const ParamDescription*>>>
    byName;
  for (const auto& d : Methods())
    for (const auto& p : d.params)
      if (Applies(p, use))
      {
        if (!byName.count(p.param.name))
          order.push_back(p.param.name);
        byName[p.param.name].push_back({ &d, &p.param });
      }
  for (const auto& name : order)
  {
    const auto& users = byName[name];
    std::string help;
    for (std::size_t i = 0; i < users.size(); ++i)
    {
      const bool sameAsNext = i + 1 < users.size() &&
                              users[i + 1].second->help == users[i].second->help &&
                              DefaultText(*users[i + 1].second) == DefaultText(*users[i].second);
      help += (help.empty() || help.back() == ' ' ? "" : "; ") + users[i].first->name +
              (sameAsNext ? ", " : ": " + users[i].second->help + DefaultText(*users[i].second));
    }
    const ParamDescription& p = *users.front().second;
    if (p.type == ParamType::Boolean)
      m.option[name] = c->add_flag(p.Flag(), m.flag[name], help);
    else
      m.option[name] = c->add_option(p.Flag(), m.text[name], help)
                         ->type_name(p.type == ParamType::Integer  ? "INT"
                                     : p.type == ParamType::Number ? "NUMBER"
                                     : p.type == ParamType::Choice ? "CHOICE"
                                     : p.type == ParamType::File   ? "FILE"
                                                                   : "TEXT");
  }
}

bool MarkOptions::Given(const std::string& name) const
{
  auto it = option.find(name);
  return it != option.end() && it->second->count() > 0;
}
bool MarkOptions::BitsGiven() const
{
  return bitsOption && bitsOption->count() > 0;
}
bool MarkOptions::StrengthGiven() const
{
  return strengthOption && strengthOption->count() > 0;
}
} // namespace meshmark::cli
