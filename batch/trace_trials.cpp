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

} // namespace

void RunTraceTrials(const TraceTrialOptions& o)
{
  const MethodDescription& method = GetMethod(o.method);
  if (!method.blind)
    throw EvaluationError(EvaluationError::Usage,
      "trace trials need a blind method (the trace of a private method is not done yet)");
  if (o.out.empty())
    throw EvaluationError(EvaluationError::Usage, "trace trials need an output folder");
  if (o.licensees < 3 || o.licensees > MaxLicensees(o.bits))
    throw EvaluationError(EvaluationError::Usage,
      "trace trials need 3 to " + std::to_string(MaxLicensees(o.bits)) + " licensees for " +
        std::to_string(o.bits) + " bits");
  MakeBenchDir(o.out);
  const std::vector<std::string> names = MeshNames(o.mesh_dir, o.meshes);
  const auto t0 = std::chrono::steady_clock::now();
  auto say = [&](const std::string& s)
  {
    if (!o.quiet)
      std::cerr << "trace-trials: " << s << "\n";
  };
  // Meshes, and their attacked unmarked variants (the "nobody" suspects).
  struct Mesh
  {
    std::string name;
    std::vector<std::pair<std::string, vtkSmartPointer<vtkPolyData>>> variants;
  };
  std::vector<Mesh> meshes;
  std::vector<std::string> skipped;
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
      say(name + " loaded");
    }
    catch (const std::exception& e)
    {
      skipped.push_back(name + ": " + e.what());
    }
  }
  if (meshes.empty())
    throw EvaluationError(EvaluationError::Input, "no mesh could be used for trace trials");
  // The attacks a marked copy may get: none, or one protocol level.
  std::vector<std::pair<std::string, std::string>> attacks = { { "none", "" } };
  for (const auto& a : AttackTable())
    for (const auto& level : ProtocolLevels(a))
      attacks.push_back({ a.name, level });

  // Read as `meshmark trace` reads: the extraction's options of a copy.
  const std::string readOptions = JsonText(nlohmann::json{ { "bits", std::to_string(o.bits) } });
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
    return [&, mine](std::size_t t) mutable
    {
      Trial r;
      r.trial = t;
      KeyedStream ks(SeedKey(o.seed), "trace-trial:" + o.method + ":" + std::to_string(t));
      const std::size_t mi = static_cast<std::size_t>(ks.NextBelow(meshes.size()));
      r.mesh = meshes[mi].name;
      const std::string key = RandomKey(ks);
      std::vector<std::pair<std::string, std::string>> codewords;
      for (std::size_t i = 0; i < o.licensees; ++i)
        codewords.push_back(
          { "L" + std::to_string(i), BitsToHex(LicenseeCodeword(key, i, o.bits)) });
      const std::size_t draw = static_cast<std::size_t>(ks.NextBelow(10));
      r.kind = draw < 5 ? "nobody" : draw < 8 ? "guilty" : "collusion";
      try
      {
        vtkSmartPointer<vtkPolyData> suspect;
        if (r.kind == "nobody")
        {
          const std::size_t vi = static_cast<std::size_t>(ks.NextBelow(mine[mi].size()));
          suspect = mine[mi][vi];
          r.attack = meshes[mi].variants[vi].first;
        }
        else
        {
          const std::size_t a = static_cast<std::size_t>(ks.NextBelow(o.licensees));
          std::size_t b = static_cast<std::size_t>(ks.NextBelow(o.licensees - 1));
          b += b >= a ? 1 : 0;
          r.guilty.push_back(codewords[a].first);
          suspect = Embed(method, mine[mi][0], key, codewords[a].second, o.bits, "");
          if (r.kind == "collusion")
          {
            r.guilty.push_back(codewords[b].first);
            suspect =
              Average(suspect, Embed(method, mine[mi][0], key, codewords[b].second, o.bits, ""));
          }
          // A quarter of them unattacked, the rest one protocol attack.
          const auto& at =
            ks.NextBelow(4) == 0
              ? attacks[0]
              : attacks[1 + static_cast<std::size_t>(ks.NextBelow(attacks.size() - 1))];
          r.attack = at.first + (at.second.empty() ? "" : ":" + at.second);
          if (at.first != "none")
            suspect = Attack(at.first, at.second, ks.NextU64() % 1000000, suspect);
        }
        ReferenceReadings refs;
        if (!o.blind_thresholds)
        {
          auto read = [&](bool complement)
          {
            return ReadSoftValues(method,
              readOptions,
              key,
              "",
              Embed(method, mine[mi][0], key, ReferencePatternHex(o.bits, complement), o.bits, ""))
              .front();
          };
          refs.pattern = read(false);
          refs.complement = read(true);
        }
        const std::vector<LicenseeScore> scores = ScoreLicensees(
          ReadSoftValues(method, readOptions, key, "", suspect), codewords, false, refs);
        double h = 0;
        for (const auto& s : scores)
          h += static_cast<double>(s.readings);
        double best = 1, innocent = 1;
        std::string bestName;
        for (const auto& s : scores)
        {
          if (s.p_value < best)
          {
            best = s.p_value;
            bestName = s.licensee;
          }
          if (std::find(r.guilty.begin(), r.guilty.end(), s.licensee) == r.guilty.end())
            innocent = std::min(innocent, s.p_value);
        }
        r.fa_best = std::min(1.0, h * best);
        r.fa_innocent = std::min(1.0, h * innocent);
        if (r.fa_best <= kDefaultFalseAccusation)
          r.accused = bestName;
      }
      catch (const std::exception& e)
      {
        r.error = e.what();
      }
      results[t] = r;
    };
  };
  RunTrials(o.trials, jobs, makeWorker, "trace-trials", 200, o.quiet);

  // The report.
  std::ostringstream csv;
  csv << "trial,kind,mesh,attack,guilty,accused,fa_best,fa_innocent,error\n";
  std::vector<double> null1, null2;
  std::size_t errors = 0, wrong = 0;
  struct Rates
  {
    std::size_t trials = 0, right = 0, wrong = 0;
  };
  std::map<std::string, Rates> guilty, collusion;
  std::vector<std::string> order;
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
      ++errors;
      continue;
    }
    const bool isWrong = !r.accused.empty() &&
                         std::find(r.guilty.begin(), r.guilty.end(), r.accused) == r.guilty.end();
    wrong += isWrong;
    if (r.kind == "nobody")
    {
      null1.push_back(r.fa_best);
      continue;
    }
    null2.push_back(r.fa_innocent);
    auto& table = r.kind == "guilty" ? guilty : collusion;
    if (!guilty.count(r.attack) && !collusion.count(r.attack))
      order.push_back(r.attack);
    auto& row = table[r.attack];
    row.trials++;
    row.right += !r.accused.empty() && !isWrong;
    row.wrong += isWrong;
  }
  WriteFileAtomically(o.out + "/trials.csv", csv.str());
  nlohmann::json summary = { { "method", o.method },
    { "trials", o.trials },
    { "errors", errors },
    { "licensees", o.licensees },
    { "bits", o.bits },
    { "meshes", names },
    { "skipped", skipped },
    { "wrong_accusations", wrong },
    { "thresholds", o.blind_thresholds ? "blind" : "references" },
    { "schema_version", 1 } };
  std::ostringstream md;
  md << "# Trace trials: " << o.method << "\n\n"
     << o.trials << " trials (" << errors << " failed), " << o.licensees
     << " licensees with key-derived Reed-Muller codewords of " << o.bits
     << " bits, a fresh key per trial, meshes of " << o.mesh_dir << " (" << meshes.size()
     << " usable). Every suspect is scored against all " << o.licensees
     << " codewords as `meshmark trace` does (soft-weighted agreement test on every reading the "
        "extraction tried, "
     << (o.blind_thresholds ? "blind thresholds"
                            : "standardized with the trial's two reference readings")
     << ", union bound over the licensees and the readings).\n\n**Wrong "
        "accusations at the default threshold ("
     << Num(kDefaultFalseAccusation) << "): " << wrong << ".**\n\n"
     << "## The false-accusation bound, measured\n\nThe rate at which an innocent's "
        "false-accusation probability falls below a threshold must not exceed it (a union "
        "bound: it may lie well below).\n\n| null case | trials | threshold | innocents below "
        "| measured rate | upper end of the 95 % interval of the nominal count | within the "
        "bound |\n|---|---|---|---|---|---|---|\n";
  nlohmann::json bounds = nlohmann::json::array();
  for (const auto& [name, v] :
    { std::pair<std::string, std::vector<double>*>{ "copy marked for nobody", &null1 },
      std::pair<std::string, std::vector<double>*>{ "innocent, another licensee guilty", &null2 } })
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
  summary["bounds"] = bounds;
  md << "\n## Accusations per attack (threshold " << Num(kDefaultFalseAccusation)
     << ")\n\n| attack | one guilty: trials | right | wrong | collusion of two: trials | one "
        "of the two accused | wrong |\n|---|---|---|---|---|---|---|\n";
  nlohmann::json per = nlohmann::json::array();
  std::sort(order.begin(),
    order.end(),
    [&](const std::string& a, const std::string& b)
    { return (a == "none") != (b == "none") ? a == "none" : a < b; });
  for (const auto& a : order)
  {
    const Rates g = guilty.count(a) ? guilty[a] : Rates{};
    const Rates c = collusion.count(a) ? collusion[a] : Rates{};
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
  summary["per_attack"] = per;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary["seconds"] = secs;
  md << "\nData: trials.csv, summary.json. Run time " << Num(secs) << " s with " << jobs
     << " jobs.\n";
  WriteFileAtomically(o.out + "/report.md", md.str());
  WriteFileAtomically(o.out + "/summary.json", JsonText(summary, 2) + "\n");
}
} // namespace meshmark
