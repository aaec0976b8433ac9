// SPDX-License-Identifier: GPL-3.0-or-later
#include "trace_trials.h"

#include "attack_protocol.h"
#include "benchmark.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "evaluation_error.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "pipeline.h"
#include "trace.h"
#include "trial_support.h"

#include "vtkAlgorithm.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <dirent.h>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

namespace meshmark
{
using namespace trials;
namespace
{
struct Trial
{
  std::size_t trial = 0;
  std::string kind, mesh, attack;
  std::vector<std::string> guilty;
  std::string accused;    // at the default threshold ("" none)
  double fa_best = 1;     // false-accusation probability of the best licensee
  double fa_innocent = 1; // ... of the best innocent
  std::string error;
};

vtkSmartPointer<vtkPolyData> Average(vtkPolyData* a, vtkPolyData* b)
{
  auto avg = MakeStage("average", {});
  avg->SetInputDataObject(1, b);
  return RunStage(avg, a);
}

void CheckOptions(const TraceTrialOptions& o, const MethodDescription& method)
{
  if (!method.blind)
    throw EvaluationError(EvaluationError::Usage,
      "trace trials need a blind method (the trace of a private method is not done yet)");
  if (o.out.empty())
    throw EvaluationError(EvaluationError::Usage, "trace trials need an output folder");
  if (o.licensees < 3 || o.licensees > MaxLicensees(o.bits))
    throw EvaluationError(EvaluationError::Usage,
      "trace trials need 3 to " + std::to_string(MaxLicensees(o.bits)) + " licensees for " +
        std::to_string(o.bits) + " bits");
}

// A mesh and its attacked unmarked variants (the "nobody" suspects).
struct Mesh
{
  std::string name;
  std::vector<std::pair<std::string, vtkSmartPointer<vtkPolyData>>> variants;
};

std::vector<Mesh> LoadMeshes(const TraceTrialOptions& o,
  const std::vector<std::string>& names,
  std::vector<std::string>& skipped)
{
  std::vector<Mesh> meshes;
  KeyedStream pool(SeedKey(o.seed), "trace-trials-pool:" + o.method);
  for (const auto& name : names)
  {
    try
    {
      Mesh m{ name, {} };
      auto mesh = Load(o.mesh_dir + "/" + name);
      m.variants.push_back({ "unmarked", mesh });
      const std::pair<const char*, const char*> attacks[] = {
        { "noise", "0.30" }, { "smooth", "10" }, { "quantize", "9" }, { "simplify", "50" }
      };
      for (const auto& [a, l] : attacks)
        m.variants.push_back(
          { std::string(a) + ":" + l, Attack(a, l, pool.NextU64() % 1000000, mesh) });
      meshes.push_back(m);
      if (!o.quiet)
        std::cerr << "trace-trials: " << name << " loaded\n";
    }
    catch (const std::exception& e)
    {
      skipped.push_back(name + ": " + e.what());
    }
  }
  if (meshes.empty())
    throw EvaluationError(EvaluationError::Input, "no mesh could be used for trace trials");
  return meshes;
}

// What every trial reads.
struct TrialSetup
{
  const TraceTrialOptions& o;
  const MethodDescription& method;
  const std::vector<Mesh>& meshes;
  // The attacks a marked copy may get: none, or one protocol level.
  std::vector<std::pair<std::string, std::string>> attacks;
  // Read as `meshmark trace` reads: the extraction's options of a copy.
  std::string read_options;
};

// The suspect of a trial: a variant of the unmarked mesh (nobody), or one
// licensee's copy or two averaged (collusion), unattacked or attacked.
vtkSmartPointer<vtkPolyData> MakeSuspect(const TrialSetup& s,
  const std::vector<vtkSmartPointer<vtkPolyData>>& variants,
  std::size_t mi,
  const std::string& key,
  const std::vector<std::pair<std::string, std::string>>& codewords,
  KeyedStream& ks,
  Trial& r)
{
  const TraceTrialOptions& o = s.o;
  if (r.kind == "nobody")
  {
    const std::size_t vi = static_cast<std::size_t>(ks.NextBelow(variants.size()));
    r.attack = s.meshes[mi].variants[vi].first;
    return variants[vi];
  }
  const std::size_t a = static_cast<std::size_t>(ks.NextBelow(o.licensees));
  std::size_t b = static_cast<std::size_t>(ks.NextBelow(o.licensees - 1));
  b += b >= a ? 1 : 0;
  r.guilty.push_back(codewords[a].first);
  auto suspect = Embed(s.method, variants[0], key, codewords[a].second, o.bits, "");
  if (r.kind == "collusion")
  {
    r.guilty.push_back(codewords[b].first);
    suspect = Average(suspect, Embed(s.method, variants[0], key, codewords[b].second, o.bits, ""));
  }
  // A quarter of them unattacked, the rest one protocol attack.
  const auto& at = ks.NextBelow(4) == 0
                     ? s.attacks[0]
                     : s.attacks[1 + static_cast<std::size_t>(ks.NextBelow(s.attacks.size() - 1))];
  r.attack = at.first + (at.second.empty() ? "" : ":" + at.second);
  if (at.first != "none")
    suspect = Attack(at.first, at.second, ks.NextU64() % 1000000, suspect);
  return suspect;
}

// The suspect scored as `meshmark trace` scores it: the false-accusation
// probabilities of the best licensee and of the best innocent.
void Score(const TrialSetup& s,
  vtkPolyData* original,
  vtkPolyData* suspect,
  const std::string& key,
  const std::vector<std::pair<std::string, std::string>>& codewords,
  Trial& r)
{
  const TraceTrialOptions& o = s.o;
  ReferenceReadings refs;
  if (!o.blind_thresholds)
  {
    auto read = [&](bool complement)
    {
      return ReadSoftValues(s.method,
        s.read_options,
        key,
        "",
        Embed(s.method, original, key, ReferencePatternHex(o.bits, complement), o.bits, ""))
        .front();
    };
    refs.pattern = read(false);
    refs.complement = read(true);
  }
  std::vector<LicenseeScore> scores = ScoreLicensees(
    ReadSoftValues(s.method, s.read_options, key, "", suspect), codewords, false, refs);
  double h = 0;
  for (const auto& sc : scores)
    h += static_cast<double>(sc.readings);
  const auto near = NeighbourCounts(key, o.licensees, o.bits, false);
  // As the trace accuses: the best by p-value, its probability with the
  // code's neighbours counted; and the best innocent's the same way.
  const LicenseeScore* best = nullptr;
  double innocent = 1;
  for (auto& sc : scores)
  {
    sc.neighbours = near;
    if (!best || sc.p_value < best->p_value)
      best = &sc;
    if (std::find(r.guilty.begin(), r.guilty.end(), sc.licensee) == r.guilty.end())
      innocent = std::min(innocent, AccusationProbability(sc, h, static_cast<double>(sc.readings)));
  }
  r.fa_best = best ? AccusationProbability(*best, h, static_cast<double>(best->readings)) : 1.0;
  r.fa_innocent = innocent;
  if (best && r.fa_best <= kDefaultFalseAccusation)
    r.accused = best->licensee;
}

// Trial t, with the worker's own copies of the meshes' variants.
Trial RunTrial(const TrialSetup& s,
  const std::vector<std::vector<vtkSmartPointer<vtkPolyData>>>& mine,
  std::size_t t)
{
  const TraceTrialOptions& o = s.o;
  Trial r;
  r.trial = t;
  KeyedStream ks(SeedKey(o.seed), "trace-trial:" + o.method + ":" + std::to_string(t));
  const std::size_t mi = static_cast<std::size_t>(ks.NextBelow(s.meshes.size()));
  r.mesh = s.meshes[mi].name;
  const std::string key = RandomKey(ks);
  std::vector<std::pair<std::string, std::string>> codewords;
  {
    std::size_t i = 0;
    for (const auto& c : LicenseeCodewords(key, o.licensees, o.bits))
      codewords.push_back({ "L" + std::to_string(i++), BitsToHex(c) });
  }
  const std::size_t draw = static_cast<std::size_t>(ks.NextBelow(10));
  r.kind = draw < 5 ? "nobody" : draw < 8 ? "guilty" : "collusion";
  try
  {
    auto suspect = MakeSuspect(s, mine[mi], mi, key, codewords, ks, r);
    Score(s, mine[mi][0], suspect, key, codewords, r);
  }
  catch (const std::exception& e)
  {
    r.error = e.what();
  }
  return r;
}

// The trials counted: the two null cases' probabilities, and per attack the
// accusations of one guilty licensee and of a collusion of two.
struct Rates
{
  std::size_t trials = 0, right = 0, wrong = 0;
};
struct Tally
{
  std::vector<double> null1, null2;
  std::size_t errors = 0, wrong = 0;
  std::map<std::string, Rates> guilty, collusion;
  std::vector<std::string> order; // attacks as first met, then sorted
};

Tally CountTrials(const std::vector<Trial>& results, std::ostringstream& csv)
{
  Tally t;
  csv << "trial,kind,mesh,attack,guilty,accused,fa_best,fa_innocent,error\n";
  for (const auto& r : results)
  {
    std::string g;
    for (const auto& x : r.guilty)
      g += (g.empty() ? "" : "+") + x;
    csv << r.trial << "," << r.kind << "," << r.mesh << "," << r.attack << "," << g << ","
        << r.accused << "," << Num(r.fa_best) << "," << Num(r.fa_innocent) << ",\"" << r.error
        << "\"\n";
    if (!r.error.empty())
    {
      ++t.errors;
      continue;
    }
    const bool isWrong = !r.accused.empty() &&
                         std::find(r.guilty.begin(), r.guilty.end(), r.accused) == r.guilty.end();
    t.wrong += isWrong;
    if (r.kind == "nobody")
    {
      t.null1.push_back(r.fa_best);
      continue;
    }
    t.null2.push_back(r.fa_innocent);
    auto& table = r.kind == "guilty" ? t.guilty : t.collusion;
    if (!t.guilty.count(r.attack) && !t.collusion.count(r.attack))
      t.order.push_back(r.attack);
    auto& row = table[r.attack];
    row.trials++;
    row.right += !r.accused.empty() && !isWrong;
    row.wrong += isWrong;
  }
  std::sort(t.order.begin(),
    t.order.end(),
    [&](const std::string& a, const std::string& b)
    { return (a == "none") != (b == "none") ? a == "none" : a < b; });
  return t;
}

// The false-accusation bound, measured: the report's table and its JSON.
nlohmann::json BoundsSection(const Tally& t, std::ostringstream& md)
{
  md << "## The false-accusation bound, measured\n\nThe rate at which an innocent's "
        "false-accusation probability falls below a threshold must not exceed it (a union "
        "bound: it may lie well below).\n\n| null case | trials | threshold | innocents below "
        "| measured rate | upper end of the 95 % interval of the nominal count | within the "
        "bound |\n|---|---|---|---|---|---|---|\n";
  nlohmann::json bounds = nlohmann::json::array();
  for (const auto& [name, v] :
    { std::pair<std::string, const std::vector<double>*>{ "copy marked for nobody", &t.null1 },
      std::pair<std::string, const std::vector<double>*>{
        "innocent, another licensee guilty", &t.null2 } })
  {
    const std::size_t n = v->size();
    for (double a : { 1e-2, 1e-3 })
    {
      const std::size_t c = static_cast<std::size_t>(
        std::count_if(v->begin(), v->end(), [&](double x) { return x <= a; }));
      const auto hi = BinomialInterval(n, a).second;
      const bool ok = c <= hi;
      bounds.push_back({ { "case", name },
        { "trials", n },
        { "threshold", a },
        { "below", c },
        { "rate", n ? double(c) / n : 0 },
        { "upper", hi },
        { "within", ok } });
      md << "| " << name << " | " << n << " | " << Num(a) << " | " << c << " | "
         << Num(n ? double(c) / n : 0) << " | " << hi << " | " << (ok ? "yes" : "**no**") << " |\n";
    }
  }
  return bounds;
}

// Accusations per attack: the report's table and its JSON.
nlohmann::json PerAttackSection(const Tally& t, std::ostringstream& md)
{
  md << "\n## Accusations per attack (threshold " << Num(kDefaultFalseAccusation)
     << ")\n\n| attack | one guilty: trials | right | wrong | collusion of two: trials | one "
        "of the two accused | wrong |\n|---|---|---|---|---|---|---|\n";
  nlohmann::json per = nlohmann::json::array();
  for (const auto& a : t.order)
  {
    const Rates g = t.guilty.count(a) ? t.guilty.at(a) : Rates{};
    const Rates c = t.collusion.count(a) ? t.collusion.at(a) : Rates{};
    per.push_back({ { "attack", a },
      { "guilty_trials", g.trials },
      { "guilty_right", g.right },
      { "guilty_wrong", g.wrong },
      { "collusion_trials", c.trials },
      { "collusion_right", c.right },
      { "collusion_wrong", c.wrong } });
    md << "| " << a << " | " << g.trials << " | " << g.right << " | " << g.wrong << " | "
       << c.trials << " | " << c.right << " | " << c.wrong << " |\n";
  }
  return per;
}
} // namespace

void RunTraceTrials(const TraceTrialOptions& o)
{
  const MethodDescription& method = GetMethod(o.method);
  CheckOptions(o, method);
  MakeBenchDir(o.out);
  const std::vector<std::string> names = MeshNames(o.mesh_dir, o.meshes);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> skipped;
  const std::vector<Mesh> meshes = LoadMeshes(o, names, skipped);
  TrialSetup setup{ o,
    method,
    meshes,
    { { "none", "" } },
    JsonText(nlohmann::json{ { "bits", std::to_string(o.bits) } }) };
  for (const auto& a : AttackTable())
    for (const auto& level : ProtocolLevels(a))
      setup.attacks.push_back({ a.name, level });

  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  vtkSMPTools::Initialize(1);
  std::vector<Trial> results(o.trials);
  auto makeWorker = [&]() -> std::function<void(std::size_t)>
  {
    std::vector<std::vector<vtkSmartPointer<vtkPolyData>>> mine;
    for (const auto& m : meshes)
    {
      mine.emplace_back();
      for (const auto& v : m.variants)
        mine.back().push_back(Copy(v.second));
    }
    return [&, mine](std::size_t t) { results[t] = RunTrial(setup, mine, t); };
  };
  RunTrials(o.trials, jobs, makeWorker, "trace-trials", 200, o.quiet);

  // The report.
  std::ostringstream csv;
  const Tally tally = CountTrials(results, csv);
  WriteFileAtomically(o.out + "/trials.csv", csv.str());
  nlohmann::json summary = { { "method", o.method },
    { "trials", o.trials },
    { "errors", tally.errors },
    { "licensees", o.licensees },
    { "bits", o.bits },
    { "meshes", names },
    { "skipped", skipped },
    { "wrong_accusations", tally.wrong },
    { "thresholds", o.blind_thresholds ? "blind" : "references" },
    { "schema_version", 1 } };
  std::ostringstream md;
  md << "# Trace trials: " << o.method << "\n\n"
     << o.trials << " trials (" << tally.errors << " failed), " << o.licensees
     << " licensees with key-derived codewords (" << kLicenseeCodeName << ") of " << o.bits
     << " bits, a fresh key per trial, meshes of " << o.mesh_dir << " (" << meshes.size()
     << " usable). Every suspect is scored against all " << o.licensees
     << " codewords as `meshmark trace` does (soft-weighted agreement test on every reading the "
        "extraction tried, "
     << (o.blind_thresholds ? "blind thresholds"
                            : "standardized with the trial's two reference readings")
     << ", union bound over the licensees and the readings).\n\n**Wrong "
        "accusations at the default threshold ("
     << Num(kDefaultFalseAccusation) << "): " << tally.wrong << ".**\n\n";
  summary["bounds"] = BoundsSection(tally, md);
  summary["per_attack"] = PerAttackSection(tally, md);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary["seconds"] = secs;
  md << "\nData: trials.csv, summary.json. Run time " << Num(secs) << " s with " << jobs
     << " jobs.\n";
  WriteFileAtomically(o.out + "/report.md", md.str());
  WriteFileAtomically(o.out + "/summary.json", JsonText(summary, 2) + "\n");
}
} // namespace meshmark
