// SPDX-License-Identifier: GPL-3.0-or-later
#include "benchmark.h"

#include "attack_protocol.h"
#include "calibration.h"
#include "crypto/keyed_prf.h"
#include "crypto/payload_codec.h"
#include "crypto/stage_key.h"
#include "description/method_description.h"
#include "evaluation_error.h"
#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/text.h"
#include "mesh/mesh_cleaning.h"
#include "mesh/mesh_types.h"
#include "pipeline.h"
#include "trial_support.h"

#include "vtkAlgorithm.h"
#include "vtkMSDM2.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkMeshMarkWriter.h"
#include "vtkMeshSanitize.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSurfaceDistance.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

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
  const nlohmann::json j = ParseJsonBounded(text, kMaxJsonDepth, &why);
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
  BenchConfig c;
  c.name = Text(file, j, "name", "bench");
  // Integers checked before conversion (a float such as 1e300 would not fit).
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
  // Mesh folder: "mesh_dir" (relative to the config), else MESHMARK_DATA,
  // else the project's fetched meshes.
  std::string dir;
  if (j.contains("mesh_dir"))
    dir = j["mesh_dir"].get<std::string>();
  else if (const char* env = std::getenv("MESHMARK_DATA"))
    dir = env;
  else
    dir = DirOf(file) + "/../data/cache/meshes";
  if (!dir.empty() && dir[0] != '/' && j.contains("mesh_dir"))
    dir = DirOf(file) + "/" + dir;
  // "key_file" (relative to the config): every cell's key, instead of one
  // derived per cell, so that a cell can be rebuilt elsewhere (ParaView).
  if (j.contains("key_file"))
  {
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
  if (!j.contains("meshes") || !j["meshes"].is_array() || j["meshes"].empty())
    Bad(file, "\"meshes\" must be a non-empty array of file names");
  for (const auto& m : j["meshes"])
  {
    const std::string n = m.get<std::string>();
    c.meshes.push_back({ n, n[0] == '/' ? n : dir + "/" + n });
  }
  if (!j.contains("methods") || !j["methods"].is_array() || j["methods"].empty())
    Bad(file, "\"methods\" must be a non-empty array");
  for (const auto& m : j["methods"])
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
    c.methods.push_back(s);
  }
  if (!j.contains("operating_points"))
    c.points = ProtocolOperatingPoints();
  else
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
  if (!j.contains("attacks") || !j["attacks"].is_array())
    Bad(file, "\"attacks\" must be an array");
  for (const auto& a : j["attacks"])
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
      c.attacks.push_back(r);
      continue;
    }
    const AttackSpec* spec = FindAttack(r.name);
    if (!spec)
      Bad(file, "unknown attack '" + r.name + "' (see meshmark attack --list)");
    if (a.is_object() && a.contains("levels"))
      for (const auto& l : a["levels"])
        r.levels.push_back(LevelString(l));
    else
      r.levels = ProtocolLevels(*spec);
    c.attacks.push_back(r);
  }
  c.hash = BitsToHex(KeyedStream(JsonText(j), "bench-config").Bits(64));
  return c;
}

namespace
{
std::string CellId(const BenchConfig& c, const BenchCell& x)
{
  std::string id = c.methods[x.method].label + "__" + c.meshes[x.mesh].name + "__" +
                   c.points[x.point].name + "__t" + std::to_string(x.trial);
  for (char& ch : id)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_')
      ch = '_';
  return id;
}

double Mrms(vtkPolyData* ref, vtkPolyData* dis, int samples, double* hausdorff = nullptr)
{
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(ref);
  d->SetDistortedData(dis);
  d->SetNumberOfSamples(samples);
  d->Update();
  if (hausdorff)
    *hausdorff = d->GetHausdorff();
  return d->GetMRMS();
}

double Msdm2(vtkPolyData* ref, vtkPolyData* dis)
{
  vtkNew<vtkMSDM2> m;
  m->SetReferenceData(ref);
  m->SetDistortedData(dis);
  m->Update();
  return m->GetMSDM2();
}

} // namespace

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

// One cell: derive key and payload, calibrate, then every attack level.
nlohmann::json RunBenchCell(const BenchConfig& c,
  const BenchCell& x,
  vtkPolyData* original,
  const std::string& marked_out)
{
  const BenchMethod& m = c.methods[x.method];
  const MethodDescription& method = GetMethod(m.method);
  const OperatingPoint& op = c.points[x.point];
  auto mesh = trials::Copy(original);
  // Key and payload from the config's seed and the cell's identity only, so
  // that a rerun, any job count and any cell order give the same numbers.
  KeyedStream ks(SeedKey(c.seed), "bench-cell:" + x.id);
  std::string key(32, '\0');
  for (auto& ch : key)
    ch = static_cast<char>(ks.NextBelow(256));
  if (!c.key.empty())
    key = c.key; // the payload still comes from the same stream
  const std::size_t payloadSize =
    c.ecc ? EccPayloadBits(static_cast<std::size_t>(c.bits)) : static_cast<std::size_t>(c.bits);
  const Bits payloadBits = ks.Bits(payloadSize);
  const std::string payload = BitsToHex(payloadBits);

  std::map<std::string, std::string> ep = {
    { "key", key }, { "payload", payload }, { "bits", std::to_string(c.bits) }
  };
  if (c.ecc)
    ep["ecc"] = "true";
  // The owner's record of a private method: a temporary file of the cell.
  struct TempFile
  {
    std::string path;
    ~TempFile()
    {
      if (!path.empty())
        std::remove(path.c_str());
    }
  } record;
  if (!method.blind)
  {
    record.path = trials::TempRecordPath();
    ep["record"] = record.path;
  }
  for (const auto& kv : m.params)
    ep[kv.first] = kv.second;
  vtkSmartPointer<vtkAlgorithm> embed = MakeStage(method.EmbedStage(), ep);
  vtkNew<vtkMeshMarkErrorObserver> errors;
  errors->Watch(embed);
  embed->SetInputDataObject(mesh);
  auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(embed);
  nlohmann::json r = { { "id", x.id },
    { "config_hash", c.hash },
    { "method", m.label },
    { "mesh", c.meshes[x.mesh].name },
    { "operating_point", op.name },
    { "trial", x.trial },
    { "payload", payload } };
  const auto t0 = std::chrono::steady_clock::now();
  Calibration cal;
  try
  {
    cal = CalibrateEmbedding(e,
      mesh,
      op,
      c.samples,
      [&]
      {
        if (errors->HasError())
          throw std::runtime_error(errors->GetErrors().front());
      });
  }
  catch (const std::exception& ex)
  {
    r["error"] = ex.what();
    return r;
  }
  if (cal.calibrated_strength > 0)
    r["calibrated_strength"] = cal.calibrated_strength;
  e->Update();
  auto marked = trials::Copy(e->GetOutputDataObject(0));
  double hausdorff = 0;
  const double mrms = Mrms(mesh, marked, c.samples, &hausdorff);
  r["strength"] = cal.strength;
  r["calibration"] = cal.evaluations;
  r["mrms_percent"] = mrms;
  r["hausdorff_percent"] = hausdorff;
  r["msdm2"] = op.metric == "msdm2" ? cal.distortion : Msdm2(mesh, marked);
  r["unreached_bits"] = e->GetUnreachedBits();
  r["embed_and_calibrate_seconds"] =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!marked_out.empty())
  {
    const std::string err = vtkMeshMarkWriter::WritePolyData(marked, marked_out);
    if (!err.empty())
      throw EvaluationError(EvaluationError::Output, err);
    r["marked_out"] = marked_out;
    return r;
  }

  nlohmann::json attacks = nlohmann::json::array();
  bool decoded = false, payloadOk = false; // the last extraction's CRC and payload (with ecc)
  auto extractBer = [&](vtkAlgorithm* source, std::string& err) -> double
  {
    decoded = payloadOk = false;
    std::map<std::string, std::string> xp = { { "key", key },
      { "bits", std::to_string(c.bits) },
      { "strength", NumberText(cal.strength) },
      { "expected_payload", payload } };
    if (c.ecc)
      xp["ecc"] = "true";
    // The embedding's values of the parameters both stages share.
    for (const auto& kv : m.params)
      if (method.FindParam(kv.first)->use == ParamUse::Both)
        xp[kv.first] = kv.second;
    if (!method.blind)
    {
      // A private method's stages take the owner's record as "record"; the
      // benchmark measures bits, so extraction never refuses a mesh.
      xp["record"] = record.path;
      if (method.FindParam("max_residual"))
        xp["max_residual"] = "100";
    }
    vtkSmartPointer<vtkAlgorithm> xs = MakeStage(method.ExtractStage(), xp);
    vtkNew<vtkMeshMarkErrorObserver> xe;
    xe->Watch(xs);
    if (source)
      xs->SetInputConnection(source->GetOutputPort());
    else
      xs->SetInputDataObject(marked);
    xs->Update();
    if (xe->HasError())
    {
      err = xe->GetErrors().front();
      return -1;
    }
    auto* xf = vtkMeshMarkExtractFilter::SafeDownCast(xs);
    decoded = xf->GetDecodedOk();
    payloadOk = xf->GetPayloadOk();
    return xf->GetBitErrorRate();
  };
  {
    std::string err;
    const double ber = extractBer(nullptr, err);
    nlohmann::json row = { { "attack", "none" }, { "level", "" }, { "ber", ber } };
    if (c.ecc)
    {
      row["decoded_ok"] = decoded;
      row["payload_ok"] = payloadOk;
    }
    attacks.push_back(row);
  }
  // The row of an attacked copy (the output of `last`, whose stages the
  // observer watched): its BER, and with ecc whether the payload came back.
  auto readAttacked = [&](nlohmann::json& row, vtkAlgorithm* last, vtkMeshMarkErrorObserver* ae)
  {
    std::string err;
    if (ae->HasError())
      err = ae->GetErrors().front();
    const double ber = err.empty() ? extractBer(last, err) : -1;
    if (!err.empty())
    {
      row["error"] = err;
      return;
    }
    row["ber"] = ber;
    if (c.ecc)
    {
      row["decoded_ok"] = decoded;
      row["payload_ok"] = payloadOk;
    }
    row["vertices"] = vtkPolyData::SafeDownCast(last->GetOutputDataObject(0))->GetNumberOfPoints();
  };
  for (const auto& a : c.attacks)
  {
    const AttackSpec* spec = a.name == "chain" ? nullptr : FindAttack(a.name);
    for (const auto& level : a.levels)
    {
      nlohmann::json row = { { "attack", a.name }, { "level", level } };
      if (!spec)
      {
        // A chain: its steps connected in order, a seed each.
        try
        {
          std::vector<vtkSmartPointer<vtkAlgorithm>> stages;
          vtkNew<vtkMeshMarkErrorObserver> ae;
          const auto steps = ChainSteps(level);
          for (std::size_t k = 0; k < steps.size(); ++k)
          {
            const AttackSpec* st = FindAttack(steps[k].first);
            const std::uint64_t seed =
              KeyedStream(SeedKey(c.seed),
                "bench-attack:" + x.id + ":chain:" + level + ":" + std::to_string(k))
                .NextU64() >>
              1;
            stages.push_back(MakeStage(st->stage, AttackParams(*st, steps[k].second, seed)));
            ae->Watch(stages.back());
            if (k == 0)
              stages.back()->SetInputDataObject(marked);
            else
              stages.back()->SetInputConnection(stages[k - 1]->GetOutputPort());
          }
          stages.back()->Update();
          readAttacked(row, stages.back(), ae);
        }
        catch (const std::exception& ex)
        {
          row["error"] = ex.what();
        }
        attacks.push_back(row);
        continue;
      }
      try
      {
        const std::uint64_t seed =
          KeyedStream(SeedKey(c.seed), "bench-attack:" + x.id + ":" + a.name + ":" + level)
            .NextU64() >>
          1;
        if (AttackTakesSeed(*spec))
          row["seed"] = seed;
        vtkSmartPointer<vtkAlgorithm> atk =
          MakeStage(spec->stage, AttackParams(*spec, level, seed));
        vtkNew<vtkMeshMarkErrorObserver> ae;
        ae->Watch(atk);
        atk->SetInputDataObject(marked);
        vtkSmartPointer<vtkPolyData> other;
        if (AttackTakesSecondCopy(*spec))
        {
          // Collusion: a second licensee's copy (another payload, the same
          // key and strength), averaged with this one; the BER is against
          // this cell's payload (the other colluder's is symmetric).
          std::map<std::string, std::string> ep2 = ep;
          ep2["payload"] = BitsToHex(KeyedStream(SeedKey(c.seed), "bench-collusion:" + x.id)
                                       .Bits(static_cast<std::size_t>(c.bits)));
          ep2["strength"] = NumberText(cal.strength);
          TempFile record2;
          if (!method.blind)
          {
            record2.path = trials::TempRecordPath();
            ep2["record"] = record2.path;
          }
          other = trials::RunStage(MakeStage(method.EmbedStage(), ep2), mesh);
          atk->SetInputDataObject(1, other);
        }
        atk->Update();
        readAttacked(row, atk, ae);
      }
      catch (const std::exception& ex)
      {
        row["error"] = ex.what();
      }
      attacks.push_back(row);
    }
  }
  r["attacks"] = attacks;
  return r;
}

// A report or cell file, written atomically; a failure is an output error.
void WriteBenchFile(const std::string& path, const std::string& text)
{
  try
  {
    WriteFileAtomically(path, text);
  }
  catch (const std::runtime_error& e)
  {
    throw EvaluationError(EvaluationError::Output, e.what());
  }
}

void MakeBenchDir(const std::string& d)
{
  if (mkdir(d.c_str(), 0755) != 0 && errno != EEXIST)
    throw EvaluationError(EvaluationError::Output, d + ": cannot create the folder");
}

namespace
{
std::string Fmt(double v, int prec = 3)
{
  if (std::isnan(v))
    return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}

} // namespace

std::string ClockText(double s)
{
  const int t = static_cast<int>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

namespace
{
// Mean over trials, per method x mesh x operating point.
struct Summary
{
  std::vector<double> strength, mrms, hausdorff, msdm2;
  std::map<std::pair<std::string, std::string>, std::vector<double>> ber; // (attack, level)
  int errors = 0;
  // With ecc: attack levels read (not "none"), those whose payload came
  // back right, and those with a raw BER <= 0.05 but no payload.
  int read = 0, payload_ok = 0, missed_at_low_ber = 0;
};

double Mean(const std::vector<double>& v)
{
  if (v.empty())
    return NAN;
  double s = 0;
  for (double x : v)
    s += x;
  return s / static_cast<double>(v.size());
}

// Distortion against strength, from every calibration step of every trial:
// one plot per mesh and operating point, one series per method.
void WriteDistortionPlots(const BenchConfig& c,
  const std::vector<nlohmann::json>& cells,
  const std::string& dir,
  nlohmann::json& plots)
{
  for (const auto& mesh : c.meshes)
    for (const auto& p : c.points)
    {
      const std::string stem = mesh.name + "_" + p.name + "_distortion";
      const std::string base = dir + "/plots/" + stem;
      std::ostringstream dat;
      std::string plotCmd;
      int index = 0;
      for (const auto& m : c.methods)
      {
        dat << "# " << m.label << "\n";
        std::vector<std::pair<double, double>> pts;
        for (const auto& r : cells)
          if (r.is_object() && r.contains("calibration") && r["mesh"] == mesh.name &&
              r["operating_point"] == p.name && r["method"] == m.label)
            for (const auto& e : r["calibration"])
              pts.emplace_back(e[0].get<double>(), e[1].get<double>());
        std::sort(pts.begin(), pts.end());
        for (const auto& q : pts)
          dat << q.first << " " << q.second << "\n";
        dat << "\n\n";
        if (!pts.empty())
          plotCmd += std::string(plotCmd.empty() ? "" : ", ") + "'" + base + ".dat' index " +
                     std::to_string(index) + " with points pt 7 title '" + m.label + "'";
        ++index;
      }
      WriteFileAtomically(base + ".dat", dat.str());
      if (plotCmd.empty())
        continue;
      const std::string metric = p.metric == "mrms" ? "MRMS (% of bbox diagonal)" : "MSDM2";
      std::ostringstream gp;
      gp << "set terminal png size 800,500 font ',11'\nset output '" << base << ".png'\n"
         << "set title '" << metric << " against strength: " << mesh.name << " (" << p.name
         << " calibration)'\nset xlabel 'strength (alpha)'\nset ylabel '" << metric
         << "'\nset logscale x\nset grid\nset key outside right\n"
         << "plot " << plotCmd << ", " << p.target
         << " with lines dt 2 lc rgb 'gray' title 'budget'\n";
      WriteFileAtomically(base + ".gp", gp.str());
      CheckOutputFile(base + ".png", "a plot"); // gnuplot writes it
      if (std::system(("gnuplot '" + base + ".gp' 2>/dev/null").c_str()) == 0)
        plots.push_back("plots/" + stem + ".png");
    }
}

void WritePlots(const BenchConfig& c,
  const std::map<std::string, Summary>& sum,
  const std::vector<nlohmann::json>& cells,
  const std::string& dir,
  bool quiet,
  nlohmann::json& plots)
{
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
  {
    if (!quiet)
      std::cerr << "bench: gnuplot not found: no plots (apt-get install gnuplot-nox)\n";
    return;
  }
  MakeBenchDir(dir + "/plots");
  for (const auto& mesh : c.meshes)
    for (const auto& a : c.attacks)
    {
      const AttackSpec* spec = FindAttack(a.name);
      if (!spec || !spec->levelParam || a.levels.size() < 2)
        continue; // chains: in the tables only
      bool numeric = true;
      for (const auto& l : a.levels)
        numeric = numeric && l.find_first_not_of("0123456789.-") == std::string::npos;
      const std::string base = dir + "/plots/" + mesh.name + "_" + a.name;
      std::ostringstream dat;
      std::string plotCmd;
      int col = 0;
      for (const auto& m : c.methods)
        for (const auto& p : c.points)
        {
          const std::string k = m.label + "|" + mesh.name + "|" + p.name;
          auto it = sum.find(k);
          if (it == sum.end())
            continue;
          dat << "# " << m.label << " " << p.name << "\n";
          for (std::size_t i = 0; i < a.levels.size(); ++i)
          {
            auto b = it->second.ber.find({ a.name, a.levels[i] });
            dat << (numeric ? a.levels[i] : std::to_string(i)) << " "
                << (b == it->second.ber.end() ? NAN : Mean(b->second)) << "\n";
          }
          dat << "\n\n";
          plotCmd += std::string(plotCmd.empty() ? "" : ", ") + "'" + base + ".dat' index " +
                     std::to_string(col++) + " with linespoints lw 2 title '" + m.label + " (" +
                     p.name + ")'";
        }
      WriteFileAtomically(base + ".dat", dat.str());
      if (plotCmd.empty())
        continue;
      std::ostringstream gp;
      gp << "set terminal png size 800,500 font ',11'\nset output '" << base << ".png'\n"
         << "set title 'BER against " << a.name << " level: " << mesh.name << "'\n"
         << "set xlabel '" << spec->unit << "'\nset ylabel 'BER (mean over " << c.trials
         << " trial(s))'\nset yrange [0:0.6]\nset grid\nset key outside right\n";
      if (!numeric)
      {
        gp << "set xtics (";
        for (std::size_t i = 0; i < a.levels.size(); ++i)
          gp << (i ? ", " : "") << "'" << a.levels[i] << "' " << i;
        gp << ")\n";
      }
      gp << "plot " << plotCmd << "\n";
      WriteFileAtomically(base + ".gp", gp.str());
      CheckOutputFile(base + ".png", "a plot"); // gnuplot writes it
      if (std::system(("gnuplot '" + base + ".gp' 2>/dev/null").c_str()) == 0)
        plots.push_back("plots/" + mesh.name + "_" + a.name + ".png");
    }
  WriteDistortionPlots(c, cells, dir, plots);
}

} // namespace

void WriteBenchReports(const BenchConfig& c,
  const std::vector<nlohmann::json>& cells,
  const std::map<std::string, nlohmann::json>& meshInfo,
  const std::string& dir,
  bool quiet,
  std::size_t cells_in_config)
{
  const bool partial = cells_in_config > cells.size();
  std::map<std::string, Summary> sum; // method|mesh|point
  for (const auto& r : cells)
  {
    Summary& s = sum[r["method"].get<std::string>() + "|" + r["mesh"].get<std::string>() + "|" +
                     r["operating_point"].get<std::string>()];
    if (r.contains("error"))
    {
      ++s.errors;
      continue;
    }
    s.strength.push_back(r["strength"].get<double>());
    s.mrms.push_back(r["mrms_percent"].get<double>());
    s.hausdorff.push_back(r["hausdorff_percent"].get<double>());
    s.msdm2.push_back(r["msdm2"].get<double>());
    for (const auto& a : r["attacks"])
      if (a.contains("ber"))
      {
        s.ber[{ a["attack"].get<std::string>(), a["level"].get<std::string>() }].push_back(
          a["ber"].get<double>());
        if (a.contains("payload_ok") && a["attack"] != "none")
        {
          const bool ok = a["payload_ok"].get<bool>();
          ++s.read;
          s.payload_ok += ok;
          s.missed_at_low_ber += !ok && a["ber"].get<double>() <= 0.05;
        }
      }
  }

  // CSV: one row per method x mesh x point x attack level.
  std::ostringstream csv;
  csv << "method,mesh,operating_point,attack,level,trials,mean_ber\n";
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& kv : sum)
  {
    std::istringstream k(kv.first);
    std::string method, mesh, point;
    std::getline(k, method, '|');
    std::getline(k, mesh, '|');
    std::getline(k, point, '|');
    nlohmann::json bers = nlohmann::json::array();
    for (const auto& b : kv.second.ber)
    {
      csv << method << "," << mesh << "," << point << "," << b.first.first << "," << b.first.second
          << "," << b.second.size() << "," << Mean(b.second) << "\n";
      bers.push_back({ { "attack", b.first.first },
        { "level", b.first.second },
        { "trials", b.second.size() },
        { "mean_ber", Mean(b.second) } });
    }
    summary.push_back({ { "method", method },
      { "mesh", mesh },
      { "operating_point", point },
      { "mean_strength", Mean(kv.second.strength) },
      { "mean_mrms_percent", Mean(kv.second.mrms) },
      { "mean_hausdorff_percent", Mean(kv.second.hausdorff) },
      { "mean_msdm2", Mean(kv.second.msdm2) },
      { "failed_trials", kv.second.errors },
      { "ber", bers } });
  }
  WriteBenchFile(dir + "/results.csv", csv.str());

  nlohmann::json plots = nlohmann::json::array();
  WritePlots(c, sum, cells, dir, quiet, plots);

  // Markdown: per mesh, the distortion reached, then BER per attack level
  // with one column per method and operating point (the protocol's layout).
  std::ostringstream md;
  md << "# MeshMark benchmark: " << c.name << "\n\n";
  if (partial)
    md << "**Partial report: " << cells.size() << " of " << cells_in_config
       << " cells done** (cells run trial by trial; the row \"trials\" gives each column's count, "
          "and every mean below is over those trials only).\n\n";
  md << "Mean over " << c.trials << " trial(s), each with its own key and "
     << (c.ecc ? std::to_string(EccPayloadBits(static_cast<std::size_t>(c.bits))) +
                   "-bit payload in " + std::to_string(c.bits) +
                   " raw bits (error correction: CRC-16 and the rate-1/2 code)"
               : std::to_string(c.bits) + "-bit payload")
     << " derived from seed " << c.seed << ". BER = fraction of raw embedded bits "
     << "wrong (before any error correction). MRMS and Hausdorff in % of the bounding-box diagonal "
     << "(Metro-style, " << c.samples << " samples per surface); MSDM2 with c = 1. "
     << "Simplification levels are the percentage of faces removed.\n\n";
  for (const auto& mesh : c.meshes)
  {
    const nlohmann::json& info = meshInfo.at(mesh.name);
    md << "## " << mesh.name << " (" << info["vertices"].get<long long>() << " vertices, "
       << info["faces"].get<long long>() << " faces, "
       << (info["closed"].get<bool>() ? "closed" : "open") << ")\n\n";
    std::vector<std::pair<std::string, const Summary*>> cols;
    for (const auto& m : c.methods)
      for (const auto& p : c.points)
      {
        auto it = sum.find(m.label + "|" + mesh.name + "|" + p.name);
        if (it != sum.end())
          cols.push_back({ m.label + ", " + p.name, &it->second });
      }
    md << "| | ";
    for (const auto& col : cols)
      md << col.first << " | ";
    md << "\n|---|";
    for (std::size_t i = 0; i < cols.size(); ++i)
      md << "---|";
    md << "\n";
    auto row = [&](const std::string& label, const std::function<std::string(const Summary&)>& f)
    {
      md << "| " << label << " | ";
      for (const auto& col : cols)
        md << f(*col.second) << " | ";
      md << "\n";
    };
    row("strength (alpha)", [](const Summary& s) { return Fmt(Mean(s.strength), 4); });
    row("embedding MRMS %", [](const Summary& s) { return Fmt(Mean(s.mrms), 4); });
    row("embedding Hausdorff %", [](const Summary& s) { return Fmt(Mean(s.hausdorff), 4); });
    row("embedding MSDM2", [](const Summary& s) { return Fmt(Mean(s.msdm2), 3); });
    row("trials", [](const Summary& s) { return std::to_string(s.strength.size() + s.errors); });
    row("failed trials", [](const Summary& s) { return std::to_string(s.errors); });
    row("BER, no attack",
      [](const Summary& s)
      {
        auto b = s.ber.find({ "none", "" });
        return b == s.ber.end() ? std::string("-") : Fmt(Mean(b->second));
      });
    for (const auto& a : c.attacks)
    {
      std::string label = a.name;
      if (a.levels.size() > 1 || !a.levels[0].empty())
      {
        label += " ";
        for (std::size_t i = 0; i < a.levels.size(); ++i)
          label += (i ? " / " : "") + a.levels[i];
      }
      row(label,
        [&](const Summary& s)
        {
          std::string cell;
          for (std::size_t i = 0; i < a.levels.size(); ++i)
          {
            auto b = s.ber.find({ a.name, a.levels[i] });
            cell +=
              (i ? " / " : "") + (b == s.ber.end() ? std::string("err") : Fmt(Mean(b->second), 2));
          }
          return cell;
        });
    }
    if (c.ecc)
    {
      row("payload decoded right (ECC), attacked",
        [](const Summary& s)
        { return std::to_string(s.payload_ok) + " of " + std::to_string(s.read); });
      row("not decoded though raw BER <= 0.05",
        [](const Summary& s) { return std::to_string(s.missed_at_low_ber); });
    }
    row("mean over all attack levels",
      [&](const Summary& s)
      {
        std::vector<double> all;
        for (const auto& b : s.ber)
          if (b.first.first != "none")
            all.push_back(Mean(b.second));
        return Fmt(Mean(all), 3);
      });
    md << "\n";
    for (const auto& r : cells)
      if (r.contains("error") && r["mesh"] == mesh.name)
        md << "- failed: " << r["method"].get<std::string>() << ", "
           << r["operating_point"].get<std::string>() << ", trial " << r["trial"].get<int>() << ": "
           << r["error"].get<std::string>() << "\n";
    md << "\n";
    for (const auto& p : plots)
      if (p.get<std::string>().find("plots/" + mesh.name + "_") == 0)
        md << "![" << p.get<std::string>() << "](" << p.get<std::string>() << ")\n";
    md << "\n";
  }
  WriteBenchFile(dir + "/report.md", md.str());

  nlohmann::json results = { { "config", c.name },
    { "config_hash", c.hash },
    { "seed", c.seed },
    { "trials", c.trials },
    { "bits", c.bits },
    { "ecc", c.ecc },
    { "meshes", meshInfo },
    { "summary", summary },
    { "plots", plots },
    { "cells", cells },
    { "cells_in_config", partial ? cells_in_config : cells.size() },
    { "partial", partial },
    { "version", MESHMARK_VERSION } };
  WriteBenchFile(dir + "/results.json", JsonText(results, 1));
}
} // namespace meshmark
