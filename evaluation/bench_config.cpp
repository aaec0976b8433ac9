// SPDX-License-Identifier: GPL-3.0-or-later
// The bench configuration: read, every value checked, and its cells listed.
#include "benchmark.h"

#include "attack_protocol.h"
#include "calibration.h"
#include "crypto/keyed_prf.h"
#include "crypto/payload_codec.h"
#include "crypto/stage_key.h"
#include "description/method_description.h"
#include "evaluation_error.h"
#include "formats/mesh_formats.h"
#include "formats/text.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace meshmark
{
namespace
{
[[noreturn]] void Bad(const std::string& file, const std::string& what)
{
  throw EvaluationError(EvaluationError::Usage, file + ": " + what);
}

// A configuration value of the expected type, or the default when absent.
std::string Text(const std::string& file,
  const nlohmann::json& j,
  const char* name,
  const std::string& fallback)
{
  if (!j.contains(name))
    return fallback;
  if (!j[name].is_string())
    Bad(file, std::string("\"") + name + "\" must be a string");
  return j[name].get<std::string>();
}

bool Flag(const std::string& file, const nlohmann::json& j, const char* name)
{
  if (!j.contains(name))
    return false;
  if (!j[name].is_boolean())
    Bad(file, std::string("\"") + name + "\" must be true or false");
  return j[name].get<bool>();
}

std::string LevelString(const nlohmann::json& v)
{
  if (v.is_string())
    return v.get<std::string>();
  if (v.is_number_integer())
    return std::to_string(v.get<long long>());
  std::ostringstream s;
  s << v.get<double>();
  return s.str();
}

std::string DirOf(const std::string& file)
{
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}

// The configuration's JSON, its keys checked against the known ones.
nlohmann::json ReadConfigJson(const std::string& file)
{
  std::string text;
  try
  {
    text = ReadFileBytes(file, std::uint64_t(64) << 20);
  }
  catch (const InputError& e)
  {
    throw EvaluationError(
      EvaluationError::Input, std::string(e.what()) + " (the bench configuration)");
  }
  std::string why;
  nlohmann::json j = ParseJsonBounded(text, kMaxJsonDepth, &why);
  if (j.is_discarded())
    Bad(file, "not valid JSON (" + why + ")");
  static const char* known[] = { "name",
    "description",
    "seed",
    "trials",
    "bits",
    "ecc",
    "samples",
    "mesh_dir",
    "meshes",
    "methods",
    "operating_points",
    "attacks",
    "key_file" };
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find_if(std::begin(known),
          std::end(known),
          [&](const char* k) { return it.key() == k; }) == std::end(known))
      Bad(file, "unknown key '" + it.key() + "'");
  return j;
}

// seed, trials, bits, samples and ecc. Integers are checked before
// conversion (a float such as 1e300 would not fit).
void ReadNumbers(const std::string& file, const nlohmann::json& j, BenchConfig& c)
{
  auto integer = [&](const char* name, long long fallback, long long lo, long long hi)
  {
    if (!j.contains(name))
      return fallback;
    const auto& v = j[name];
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<unsigned long long>() >
                                                               static_cast<unsigned long long>(hi)))
      Bad(file,
        std::string("\"") + name + "\" must be an integer in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "]");
    const long long x = v.get<long long>();
    if (x < lo || x > hi)
      Bad(file,
        std::string("\"") + name + "\" must be an integer in [" + std::to_string(lo) + ", " +
          std::to_string(hi) + "]");
    return x;
  };
  c.seed = static_cast<std::uint64_t>(integer("seed", 1, 0, std::numeric_limits<long long>::max()));
  c.trials = static_cast<int>(integer("trials", 5, 1, 1000000));
  c.bits = static_cast<int>(integer("bits", 64, 1, 4096));
  c.samples = static_cast<int>(integer("samples", 100000, 100, 100000000));
  if (j.contains("ecc"))
  {
    if (!j["ecc"].is_boolean())
      Bad(file, "\"ecc\" must be true or false");
    c.ecc = j["ecc"].get<bool>();
    if (c.ecc && c.bits < static_cast<int>(CodedLength(1)))
      Bad(file, "\"ecc\" needs at least " + std::to_string(CodedLength(1) + 32) + " bits");
  }
  if (c.trials < 1 || c.bits < 1 || c.samples < 100)
    Bad(file, "trials, bits and samples must be positive (samples >= 100)");
}

// The mesh folder: "mesh_dir" (relative to the config), else MESHMARK_DATA,
// else the project's fetched meshes.
std::string MeshDir(const std::string& file, const nlohmann::json& j)
{
  std::string dir;
  if (j.contains("mesh_dir"))
    dir = j["mesh_dir"].get<std::string>();
  else if (const char* env = std::getenv("MESHMARK_DATA"))
    dir = env;
  else
    dir = DirOf(file) + "/../data/cache/meshes";
  if (!dir.empty() && dir[0] != '/' && j.contains("mesh_dir"))
    dir = DirOf(file) + "/" + dir;
  return dir;
}

void ReadMeshes(const std::string& file,
  const nlohmann::json& j,
  const std::string& dir,
  BenchConfig& c)
{
  if (!j.contains("meshes") || !j["meshes"].is_array() || j["meshes"].empty())
    Bad(file, "\"meshes\" must be a non-empty array of file names");
  for (const auto& m : j["meshes"])
  {
    const std::string n = m.get<std::string>();
    c.meshes.push_back({ n, n[0] == '/' ? n : dir + "/" + n });
  }
}

// "key_file" (relative to the config): every cell's key, instead of one
// derived per cell, so that a cell can be rebuilt elsewhere (ParaView).
void ReadKey(const std::string& file, const nlohmann::json& j, BenchConfig& c)
{
  if (!j.contains("key_file"))
    return;
  if (!j["key_file"].is_string())
    Bad(file, "\"key_file\" must be a file name");
  std::string kf = j["key_file"].get<std::string>();
  if (!kf.empty() && kf[0] != '/')
    kf = DirOf(file) + "/" + kf;
  try
  {
    c.key = ReadKeyFile(kf);
  }
  catch (const InputError& e)
  {
    throw EvaluationError(EvaluationError::Input, file + ": " + e.what());
  }
}

// A method: a name, or an object with "method", "label" and "params" (each
// checked against the method's embedding parameters).
BenchMethod ReadMethod(const std::string& file, const nlohmann::json& m)
{
  BenchMethod s;
  if (m.is_string())
    s.method = s.label = m.get<std::string>();
  else if (m.is_object())
  {
    s.method = Text(file, m, "method", "");
    // "area_weighted" and "equal_area" at the top level: the method's
    // parameters of the same names (older configurations).
    const bool area = Flag(file, m, "area_weighted"), equal = Flag(file, m, "equal_area");
    if (area)
      s.params["area_weighted"] = "true";
    if (equal)
      s.params["equal_area"] = "true";
    s.label = Text(file, m, "label", s.method + (area ? "-area" : "") + (equal ? "-ea" : ""));
    if (m.contains("params"))
    {
      if (!m["params"].is_object())
        Bad(file, "a method's \"params\" must be an object");
      for (auto it = m["params"].begin(); it != m["params"].end(); ++it)
        s.params[it.key()] = it->is_string() ? it->get<std::string>() : it->dump();
    }
  }
  else
    Bad(file, "a method is a name or an object with \"method\"");
  const MethodDescription* md = FindMethod(s.method);
  if (!md)
    Bad(file, "unknown method '" + s.method + "' (known: " + MethodNames() + ")");
  for (auto& kv : s.params)
  {
    const MethodParam* p = md->FindParam(kv.first);
    if (!p || p->use == ParamUse::Extract)
      Bad(file, kv.first + " is not an embedding parameter of " + s.method);
    try
    {
      kv.second = p->param.Check(kv.second);
    }
    catch (const std::invalid_argument& e)
    {
      Bad(file, s.method + ": " + e.what());
    }
  }
  return s;
}

void ReadOperatingPoints(const std::string& file, const nlohmann::json& j, BenchConfig& c)
{
  if (!j.contains("operating_points"))
  {
    c.points = ProtocolOperatingPoints();
    return;
  }
  for (const auto& p : j["operating_points"])
  {
    if (!p.is_object() || (p.contains("target") && !p["target"].is_number()))
      Bad(file, "an operating point needs a name, metric 'mrms' or 'msdm2' and a target > 0");
    OperatingPoint o{
      Text(file, p, "name", ""), Text(file, p, "metric", ""), p.value("target", 0.0)
    };
    if ((o.metric != "mrms" && o.metric != "msdm2") || !(o.target > 0) || o.name.empty())
      Bad(file, "an operating point needs a name, metric 'mrms' or 'msdm2' and a target > 0");
    c.points.push_back(o);
  }
}

// An attack: a name (the protocol's levels), an object with "name" and
// "levels", or a chain with its "levels" ("simplify:50+noise:0.1").
AttackRun ReadAttack(const std::string& file, const nlohmann::json& a)
{
  AttackRun r;
  r.name = a.is_string() ? a.get<std::string>() : a.is_object() ? Text(file, a, "name", "") : "";
  if (r.name == "chain")
  {
    if (!a.is_object() || !a.contains("levels") || !a["levels"].is_array() || a["levels"].empty())
      Bad(file, "a chain needs \"levels\": a list such as \"simplify:50+noise:0.1\"");
    for (const auto& l : a["levels"])
    {
      r.levels.push_back(LevelString(l));
      try
      {
        ChainSteps(r.levels.back());
      }
      catch (const EvaluationError& e)
      {
        Bad(file, e.what());
      }
    }
    return r;
  }
  const AttackSpec* spec = FindAttack(r.name);
  if (!spec)
    Bad(file, "unknown attack '" + r.name + "' (see meshmark attack --list)");
  if (a.is_object() && a.contains("levels"))
    for (const auto& l : a["levels"])
      r.levels.push_back(LevelString(l));
  else
    r.levels = ProtocolLevels(*spec);
  return r;
}

std::string CellId(const BenchConfig& c, const BenchCell& x)
{
  std::string id = c.methods[x.method].label + "__" + c.meshes[x.mesh].name + "__" +
                   c.points[x.point].name + "__t" + std::to_string(x.trial);
  for (char& ch : id)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_')
      ch = '_';
  return id;
}
} // namespace

std::vector<std::pair<std::string, std::string>> ChainSteps(const std::string& chain)
{
  std::vector<std::pair<std::string, std::string>> steps;
  std::size_t at = 0;
  while (at <= chain.size())
  {
    const std::size_t end = std::min(chain.find('+', at), chain.size());
    const std::string step = chain.substr(at, end - at);
    const std::size_t colon = step.find(':');
    const std::string name = step.substr(0, colon);
    const std::string level = colon == std::string::npos ? "" : step.substr(colon + 1);
    const AttackSpec* spec = FindAttack(name);
    if (!spec || AttackTakesSecondCopy(*spec))
      throw EvaluationError(EvaluationError::Usage,
        "chain '" + chain + "': unknown attack '" + name + "' (see meshmark attack --list)");
    AttackParams(*spec, level, 0); // checks the level
    steps.push_back({ name, level });
    at = end + 1;
  }
  return steps;
}

BenchConfig LoadBenchConfig(const std::string& file)
{
  const nlohmann::json j = ReadConfigJson(file);
  BenchConfig c;
  c.name = Text(file, j, "name", "bench");
  ReadNumbers(file, j, c);
  const std::string dir = MeshDir(file, j);
  ReadKey(file, j, c);
  ReadMeshes(file, j, dir, c);
  if (!j.contains("methods") || !j["methods"].is_array() || j["methods"].empty())
    Bad(file, "\"methods\" must be a non-empty array");
  for (const auto& m : j["methods"])
    c.methods.push_back(ReadMethod(file, m));
  ReadOperatingPoints(file, j, c);
  if (!j.contains("attacks") || !j["attacks"].is_array())
    Bad(file, "\"attacks\" must be an array");
  for (const auto& a : j["attacks"])
    c.attacks.push_back(ReadAttack(file, a));
  c.hash = BitsToHex(KeyedStream(JsonText(j), "bench-config").Bits(64));
  return c;
}

std::vector<BenchCell> ListBenchCells(const BenchConfig& c)
{
  std::vector<BenchCell> cells;
  for (std::size_t mi = 0; mi < c.methods.size(); ++mi)
    for (std::size_t me = 0; me < c.meshes.size(); ++me)
      for (std::size_t pi = 0; pi < c.points.size(); ++pi)
        for (int t = 0; t < c.trials; ++t)
        {
          BenchCell x{ mi, me, pi, t, "" };
          x.id = CellId(c, x);
          cells.push_back(x);
        }
  return cells;
}

} // namespace meshmark
