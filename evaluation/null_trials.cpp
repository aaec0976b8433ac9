// SPDX-License-Identifier: GPL-3.0-or-later
#include "null_trials.h"

#include "attack_protocol.h"
#include "benchmark.h"
#include "crypto/detection.h"
#include "crypto/keyed_prf.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "evaluation_error.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "pipeline.h"
#include "trial_support.h"

#include "vtkAlgorithm.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace meshmark
{
using namespace trials;
namespace
{
struct Suspect
{
  std::string mesh, variant;
  vtkSmartPointer<vtkPolyData> pd;
  std::size_t original = 0; // index of its mesh's unmarked copy
  int record = -1;          // private methods: the record it is read with
};

struct Record
{
  std::string key, payload, path;
};

struct TrialResult
{
  std::size_t trial = 0;
  std::string mesh, variant, test;
  double p = 1, p_ecc = -1;
  int agree = 0;
  std::string error;
};

struct Extraction
{
  double p = 1;
  int agree = 0;
  std::string test;
};

Extraction Extract(const MethodDescription& m,
  vtkPolyData* suspect,
  const std::string& key,
  const std::string& expect,
  std::size_t bits,
  bool ecc,
  const std::string& record)
{
  std::map<std::string, std::string> p = { { "key", key },
    { "bits", std::to_string(m.blind ? bits : 0) },
    { "ecc", ecc ? "true" : "false" } };
  if (!expect.empty())
    p["expected_payload"] = expect;
  if (!record.empty())
    p["record"] = record;
  auto x = MakeStage(m.ExtractStage(), p);
  RunStage(x, suspect);
  auto* f = vtkMeshMarkExtractFilter::SafeDownCast(x);
  return { f->GetPValue(), f->GetAgreeingBits(), f->GetDetectionTest() };
}

// The suspects the null trials draw from, built once (deterministically
// from the seed), and the private methods' records they are read with.
struct SuspectPool
{
  std::vector<Suspect> suspects;
  std::vector<Record> records;
  std::vector<std::string> skipped;
};

// One mesh's suspects: unmarked, attacked, marked under another key (and,
// private, our record's key with its own payload), marked by another method.
std::vector<Suspect> SuspectsOf(const NullTrialOptions& o,
  const MethodDescription& method,
  const MethodDescription& other,
  const std::string& name,
  vtkPolyData* mesh,
  std::size_t first,
  KeyedStream& pool,
  std::vector<Record>& records)
{
  std::vector<Suspect> mine;
  mine.push_back({ name, "unmarked", mesh, first, -1 });
  const std::pair<const char*, const char*> attacks[] = {
    { "noise", "0.30" }, { "smooth", "10" }, { "quantize", "9" }, { "simplify", "50" }
  };
  for (const auto& [a, l] : attacks)
    mine.push_back(
      { name, std::string(a) + ":" + l, Attack(a, l, pool.NextU64() % 1000000, mesh), first, -1 });
  const std::string k1 = RandomKey(pool);
  const std::string p1 = BitsToHex(pool.Bits(o.bits));
  int rec = -1;
  if (!method.blind)
  {
    Record r{ RandomKey(pool), BitsToHex(pool.Bits(o.bits)), TempRecordPath() };
    auto marked = Embed(method, mesh, r.key, r.payload, o.bits, r.path);
    records.push_back(r);
    rec = static_cast<int>(records.size() - 1);
    mine.push_back({ name, "marked-same-key-other-payload", marked, first, rec });
    const std::string tmp = TempRecordPath();
    mine.push_back(
      { name, "marked-other-key", Embed(method, mesh, k1, p1, o.bits, tmp), first, rec });
    std::remove(tmp.c_str());
    for (auto& s : mine)
      s.record = rec;
  }
  else
    mine.push_back(
      { name, "marked-other-key", Embed(method, mesh, k1, p1, o.bits, ""), first, -1 });
  mine.push_back({ name,
    "marked-" + other.name,
    Embed(other, mesh, RandomKey(pool), BitsToHex(pool.Bits(64)), 64, ""),
    first,
    rec });
  return mine;
}

SuspectPool BuildSuspectPool(const NullTrialOptions& o,
  const MethodDescription& method,
  const MethodDescription& other,
  const std::vector<std::string>& names,
  const std::function<void(const std::string&)>& say)
{
  KeyedStream pool(SeedKey(o.seed), "null-trials-pool:" + o.method);
  SuspectPool sp;
  for (const auto& name : names)
  {
    vtkSmartPointer<vtkPolyData> mesh;
    try
    {
      mesh = Load(o.mesh_dir + "/" + name);
    }
    catch (const std::exception& e)
    {
      sp.skipped.push_back(name + ": " + e.what());
      continue;
    }
    const std::size_t first = sp.suspects.size();
    try
    {
      const std::vector<Suspect> mine =
        SuspectsOf(o, method, other, name, mesh, first, pool, sp.records);
      sp.suspects.insert(sp.suspects.end(), mine.begin(), mine.end());
      say(name + ": " + std::to_string(mine.size()) + " suspects");
    }
    catch (const std::exception& e)
    {
      sp.suspects.resize(first);
      sp.skipped.push_back(name + ": " + e.what());
    }
  }
  if (sp.suspects.empty())
    throw EvaluationError(EvaluationError::Input, "no mesh could be used for null trials");
  return sp;
}

// Trial t: a suspect, a key and a payload drawn from the trial's number
// alone; `mine` is the worker's own copy of the suspects.
TrialResult NullTrial(const NullTrialOptions& o,
  const MethodDescription& method,
  const SuspectPool& sp,
  const std::vector<vtkSmartPointer<vtkPolyData>>& mine,
  std::size_t t)
{
  TrialResult r;
  r.trial = t;
  KeyedStream ks(SeedKey(o.seed), "null-trial:" + o.method + ":" + std::to_string(t));
  const std::size_t si = static_cast<std::size_t>(ks.NextBelow(sp.suspects.size()));
  const Suspect& s = sp.suspects[si];
  r.mesh = s.mesh;
  r.variant = s.variant;
  std::string key = RandomKey(ks);
  const std::string expect = BitsToHex(ks.Bits(o.bits));
  const bool sameKey = method.blind && ks.NextBelow(8) == 0;
  const bool alsoEcc = method.blind && ks.NextBelow(4) == 0;
  try
  {
    vtkPolyData* suspect = mine[si];
    vtkSmartPointer<vtkPolyData> own;
    std::string record;
    if (!method.blind)
    {
      key = sp.records[static_cast<std::size_t>(s.record)].key;
      record = sp.records[static_cast<std::size_t>(s.record)].path;
    }
    if (sameKey)
    {
      // Marked under this very key, with another payload.
      own = Embed(method, mine[s.original], key, BitsToHex(ks.Bits(o.bits)), o.bits, "");
      suspect = own;
      r.variant = "marked-same-key-other-payload";
    }
    const Extraction x = Extract(method, suspect, key, expect, o.bits, false, record);
    r.p = x.p;
    r.agree = x.agree;
    r.test = x.test;
    if (alsoEcc)
      r.p_ecc = Extract(method, suspect, key, "", 172, true, record).p;
  }
  catch (const std::exception& e)
  {
    r.error = e.what();
  }
  return r;
}

// The trials, in parallel; each result depends on its number only.
std::vector<TrialResult> RunNullExtractions(const NullTrialOptions& o,
  const MethodDescription& method,
  const SuspectPool& sp,
  int jobs)
{
  vtkSMPTools::Initialize(1);
  std::vector<TrialResult> results(o.trials);
  auto makeWorker = [&]() -> std::function<void(std::size_t)>
  {
    // A thread reads its own copies: VTK's pipeline writes into its inputs.
    std::vector<vtkSmartPointer<vtkPolyData>> mine;
    for (const auto& s : sp.suspects)
      mine.push_back(Copy(s.pd));
    return [&, mine](std::size_t t) { results[t] = NullTrial(o, method, sp, mine, t); };
  };
  RunTrials(o.trials, jobs, makeWorker, "null-trials", 1000, o.quiet);
  return results;
}

struct Positive
{
  std::string mesh, attack;
  double p = 1;
  std::string error;
};

// Positive trials: marked copies after each protocol attack.
std::vector<Positive> RunPositiveTrials(const NullTrialOptions& o,
  const MethodDescription& method,
  const std::function<void(const std::string&)>& say)
{
  std::vector<Positive> positives;
  for (const auto& name : o.positive_meshes)
  {
    KeyedStream ks(SeedKey(o.seed), "positive:" + o.method + ":" + name);
    const std::string key = RandomKey(ks);
    const std::string payload = BitsToHex(ks.Bits(o.bits));
    std::string record = method.blind ? "" : TempRecordPath();
    try
    {
      auto mesh = Load(o.mesh_dir + "/" + name);
      auto marked = Embed(method, mesh, key, payload, o.bits, record);
      positives.push_back(
        { name, "none", Extract(method, marked, key, payload, o.bits, false, record).p, "" });
      for (const auto& a : AttackTable())
        for (const auto& level : ProtocolLevels(a))
        {
          Positive pos{ name, std::string(a.name) + (level.empty() ? "" : ":" + level), 1, "" };
          try
          {
            auto attacked = Attack(a.name, level, ks.NextU64() % 1000000, marked);
            pos.p = Extract(method, attacked, key, payload, o.bits, false, record).p;
          }
          catch (const std::exception& e)
          {
            pos.error = e.what();
          }
          positives.push_back(pos);
        }
      say("positives on " + name + " done");
    }
    catch (const std::exception& e)
    {
      positives.push_back({ name, "embedding", 1, e.what() });
    }
    if (!record.empty())
      std::remove(record.c_str());
  }
  return positives;
}

// null.csv; the sorted null p-values and error-correction p-values.
std::size_t WriteNullCsv(const NullTrialOptions& o,
  const std::vector<TrialResult>& results,
  std::vector<double>& ps,
  std::vector<double>& eccs)
{
  std::size_t errors = 0;
  std::ostringstream csv;
  csv << "trial,mesh,variant,p_value,agreeing_bits,p_value_ecc,error\n";
  for (const auto& r : results)
  {
    csv << r.trial << "," << r.mesh << "," << r.variant << "," << Num(r.p) << "," << r.agree << ","
        << (r.p_ecc >= 0 ? Num(r.p_ecc) : "") << ",\"" << r.error << "\"\n";
    if (!r.error.empty())
    {
      ++errors;
      continue;
    }
    ps.push_back(r.p);
    if (r.p_ecc >= 0)
      eccs.push_back(r.p_ecc);
  }
  WriteFileAtomically(o.out + "/null.csv", csv.str());
  std::sort(ps.begin(), ps.end());
  std::sort(eccs.begin(), eccs.end());
  return errors;
}

// The measured alarm rates against the nominal ones, with their binomial
// intervals; and those of the error-correction test.
void ReportRates(const std::vector<double>& ps,
  const std::vector<double>& eccs,
  nlohmann::json& summary,
  std::ostringstream& md)
{
  const std::size_t n = ps.size();
  nlohmann::json rates = nlohmann::json::array();
  for (double a : { 1e-2, 1e-3, 1e-4 })
  {
    if (a * static_cast<double>(n) < 3)
      continue;
    const std::size_t c =
      static_cast<std::size_t>(std::upper_bound(ps.begin(), ps.end(), a) - ps.begin());
    const auto [lo, hi] = BinomialInterval(n, a);
    const bool within = c >= lo && c <= hi;
    rates.push_back({ { "nominal", a },
      { "alarms", c },
      { "rate", n ? double(c) / n : 0 },
      { "interval", { lo, hi } },
      { "within", within } });
    md << "| " << Num(a) << " | " << c << " | " << Num(n ? double(c) / n : 0) << " | [" << lo
       << ", " << hi << "] | " << (within ? "yes" : "**no**") << " |\n";
  }
  summary["rates"] = rates;
  if (eccs.empty())
    return;
  nlohmann::json er = nlohmann::json::array();
  md << "\nError-correction test (no expected payload; 172 raw bits, 64-bit payload), "
     << eccs.size()
     << " of the trials: conservative by construction (a union bound over our "
        "codewords), so at most the nominal rate.\n\n| nominal rate | alarms | "
        "measured rate |\n|---|---|---|\n";
  for (double a : { 1e-2, 1e-3, 1e-4 })
  {
    const std::size_t c =
      static_cast<std::size_t>(std::upper_bound(eccs.begin(), eccs.end(), a) - eccs.begin());
    er.push_back({ { "nominal", a }, { "alarms", c }, { "rate", double(c) / eccs.size() } });
    md << "| " << Num(a) << " | " << c << " | " << Num(double(c) / eccs.size()) << " |\n";
  }
  summary["error_correction_rates"] = er;
}

// Positives: detection at the default false alarm, per attack
// (positive.csv and the report); their sorted p-values.
std::vector<double> ReportPositives(const NullTrialOptions& o,
  const std::vector<Positive>& positives,
  nlohmann::json& summary,
  std::ostringstream& md)
{
  std::ostringstream pcsv;
  pcsv << "mesh,attack,p_value,detected,error\n";
  std::map<std::string, std::pair<int, int>> byAttack; // detected, trials
  std::vector<std::string> order;
  std::vector<double> pp;
  for (const auto& pos : positives)
  {
    const bool det = pos.error.empty() && pos.p <= kDefaultFalseAlarm;
    pcsv << pos.mesh << "," << pos.attack << "," << Num(pos.p) << "," << det << ",\"" << pos.error
         << "\"\n";
    if (!pos.error.empty())
      continue;
    if (!byAttack.count(pos.attack))
      order.push_back(pos.attack);
    byAttack[pos.attack].first += det;
    byAttack[pos.attack].second += 1;
    pp.push_back(pos.p);
  }
  WriteFileAtomically(o.out + "/positive.csv", pcsv.str());
  if (!positives.empty())
  {
    nlohmann::json pj = nlohmann::json::array();
    md << "\nDetection at the default false alarm (" << Num(kDefaultFalseAlarm)
       << ") of marked copies of " << o.positive_meshes.size()
       << " meshes after each protocol attack (default strength):\n\n| attack | detected | "
          "trials |\n|---|---|---|\n";
    for (const auto& a : order)
    {
      const auto [d, t] = byAttack[a];
      pj.push_back({ { "attack", a }, { "detected", d }, { "trials", t } });
      md << "| " << a << " | " << d << " | " << t << " |\n";
    }
    summary["positives"] = pj;
  }
  std::sort(pp.begin(), pp.end());
  return pp;
}

// ROC (the false-alarm and detection rates at each threshold) and the
// tail QQ plot of the null p-values: data files and pictures.
void WriteRocAndQq(const NullTrialOptions& o,
  const std::vector<double>& ps,
  const std::vector<double>& pp,
  nlohmann::json& summary)
{
  const std::size_t n = ps.size();
  std::ostringstream roc;
  nlohmann::json rocj = nlohmann::json::array();
  for (double e = -12; e <= 0; e += 0.25)
  {
    const double a = std::pow(10.0, e);
    const double fpr = n ? double(std::upper_bound(ps.begin(), ps.end(), a) - ps.begin()) / n : 0;
    const double tpr =
      pp.empty() ? 0 : double(std::upper_bound(pp.begin(), pp.end(), a) - pp.begin()) / pp.size();
    roc << a << " " << fpr << " " << tpr << "\n";
    rocj.push_back({ { "threshold", a }, { "false_alarm_rate", fpr }, { "detection_rate", tpr } });
  }
  summary["roc"] = rocj;
  WriteFileAtomically(o.out + "/roc.dat", roc.str());
  std::ostringstream qq;
  for (std::size_t i = 0; i < n; ++i)
    if (i < 2000 || i % 50 == 0)
      qq << (i + 0.5) / n << " " << std::max(ps[i], 1e-300) << "\n";
  WriteFileAtomically(o.out + "/qq.dat", qq.str());
  const double floor = n >= 100000 ? 1e-5 : 1e-4;
  Plot("set terminal pngcairo size 800,600\nset output '" + o.out +
       "/qq.png'\nset logscale xy\nset xrange [" + Num(floor) + ":1]\nset yrange [" + Num(floor) +
       ":1]\nset xlabel 'expected p (uniform)'\nset ylabel 'measured p'\nset key left top\nset "
       "title 'Null p-values, " +
       o.method + " (" + std::to_string(n) + " trials)'\nplot '" + o.out +
       "/qq.dat' using 1:2 with points pt 7 ps 0.4 title 'null trials', x with lines title "
       "'uniform'\n");
  Plot("set terminal pngcairo size 800,600\nset output '" + o.out +
       "/roc.png'\nset logscale x\nset xrange [1e-5:1]\nset yrange [0:1.02]\nset xlabel 'false "
       "alarm rate (null trials)'\nset ylabel 'detection rate (marked, attacked)'\nset key right "
       "bottom\nset title 'ROC, " +
       o.method + "'\nplot '" + o.out + "/roc.dat' using 2:3 with linespoints title 'measured', '" +
       o.out + "/roc.dat' using 1:1 with lines title 'chance (detection = false alarm)' \n");
}

// Kolmogorov-Smirnov distance of sorted p-values from the uniform.
double KsStatistic(const std::vector<double>& ps)
{
  const std::size_t n = ps.size();
  double D = 0;
  for (std::size_t i = 0; i < n; ++i)
    D = std::max({ D,
      std::fabs(static_cast<double>(i + 1) / n - ps[i]),
      std::fabs(ps[i] - static_cast<double>(i) / n) });
  return D;
}
} // namespace

void RunNullTrials(const NullTrialOptions& o)
{
  const MethodDescription& method = GetMethod(o.method);
  const MethodDescription& other =
    GetMethod(o.method.rfind("cho", 0) == 0 ? "geodesic-var" : "cho-mean");
  if (o.out.empty())
    throw EvaluationError(EvaluationError::Usage, "null trials need an output folder");
  MakeBenchDir(o.out);
  const std::vector<std::string> names = MeshNames(o.mesh_dir, o.meshes);
  const auto t0 = std::chrono::steady_clock::now();
  const std::function<void(const std::string&)> say = [&](const std::string& s)
  {
    if (!o.quiet)
      std::cerr << "null-trials: " << s << "\n";
  };
  SuspectPool sp = BuildSuspectPool(o, method, other, names, say);
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::vector<TrialResult> results = RunNullExtractions(o, method, sp, jobs);
  const std::vector<Positive> positives = RunPositiveTrials(o, method, say);
  for (const auto& r : sp.records)
    std::remove(r.path.c_str());

  std::vector<double> ps, eccs;
  const std::size_t errors = WriteNullCsv(o, results, ps, eccs);
  const std::size_t n = ps.size();
  const double D = KsStatistic(ps);
  const double ksP = n ? KolmogorovQ(std::sqrt(static_cast<double>(n)) * D) : 1;
  nlohmann::json summary = { { "method", o.method },
    { "bits", o.bits },
    { "trials", o.trials },
    { "errors", errors },
    { "meshes", names },
    { "skipped", sp.skipped },
    { "ks_statistic", D },
    { "ks_p_value", ksP },
    { "schema_version", 1 } };
  std::ostringstream md;
  md << "# Null trials: " << o.method << "\n\n"
     << n << " null trials (" << errors << " failed), " << o.bits << " bits, seed " << o.seed
     << "; suspects: every usable mesh of " << o.mesh_dir
     << " unmarked, attacked (noise 0.3 %, 10 smoothing iterations, 9-bit quantization, QEM 50 %), "
        "marked under another key, under the same key with another payload, and by "
     << other.name << ". Each trial draws a suspect, a key and a payload.\n\n"
     << "Kolmogorov-Smirnov against the uniform distribution: D = " << Num(D)
     << ", p = " << Num(ksP)
     << ".\n\n| nominal rate | measured alarms | measured rate | 95 % interval of the nominal "
        "count | within |\n|---|---|---|---|---|\n";
  ReportRates(ps, eccs, summary, md);
  const std::vector<double> pp = ReportPositives(o, positives, summary, md);
  WriteRocAndQq(o, ps, pp, summary);
  md << "\nPictures: qq.png (tail QQ plot), roc.png. Data: null.csv, positive.csv, summary.json.\n";
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary["seconds"] = secs;
  md << "\nRun time " << Num(secs) << " s with " << jobs << " jobs.\n";
  WriteFileAtomically(o.out + "/report.md", md.str());
  WriteFileAtomically(o.out + "/summary.json", JsonText(summary, 2) + "\n");
}
} // namespace meshmark
