// SPDX-License-Identifier: GPL-3.0-or-later
// A trace job: every suspect read and scored against the registry, the
// report (docs/batch.md).
#include "batch_detail.h"

#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "pipeline.h"
#include "trace_index.h"
#include "worker_pool.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace meshmark::batch_detail
{
std::string TraceOne(const Job& job, const TraceCatalogue& catalogue, std::size_t t)
{
  try
  {
    RunFiles task;
    TraceResult r = TraceSuspect(
      Join(job.dir, job.inputs[t]), catalogue, job.keys, job.false_accusation, job.candidates);
    json j = r.ToJson();
    j["ok"] = true;
    return JsonText(j);
  }
  catch (const RunError& e)
  {
    return JsonText(ErrorResult(e.kind == RunError::Input ? "input" : "processing", e.what()));
  }
  catch (const std::exception& e)
  {
    return JsonText(ErrorResult("processing", e.what()));
  }
}

json CatalogueJson(const TraceCatalogue& c)
{
  return { { "models", c.models },
    { "licensees", LicenseesJson(c.licensees) },
    { "copies", c.copies },
    { "references", c.references },
    { "root", c.root },
    { "key_fingerprint", c.key_fingerprint },
    { "registry", c.registry },
    { "head", c.head } };
}

TraceCatalogue CatalogueFromJson(const json& j)
{
  TraceCatalogue c{ j.at("models").get<std::vector<ModelRow>>(),
    LicenseesFromJson(j.at("licensees")),
    j.at("copies").get<std::vector<CopyRow>>(),
    j.at("references").get<std::vector<ReferenceRow>>(),
    j.at("root").get<std::string>() };
  c.key_fingerprint = j.at("key_fingerprint").get<std::string>();
  c.registry = j.at("registry").get<std::string>();
  c.head = j.at("head").get<std::string>();
  c.index = TraceIndex::Build(c);
  return c;
}

BatchOutcome RunTraceJob(const Job& job, const BatchOptions& o)
{
  RunFiles files;
  DeclareInputFile(job.file, "the job file");
  for (const auto& k : job.key_files)
    DeclareKeyFile(k);
  DeclareInputFile(job.registry, "the registry");
  TraceCatalogue catalogue;
  ShareSetup(o.cluster,
    [&]
    {
      const auto registry = OpenJobRegistry(job, o, false);
      catalogue = TraceCatalogue::From(*registry);
      MakeDirs(job.out);
      return json{ { "catalogue", CatalogueJson(catalogue) } };
    });
  files.ConfineOutputsTo(job.out);
  std::vector<std::size_t> tasks(job.inputs.size());
  for (std::size_t i = 0; i < tasks.size(); ++i)
    tasks[i] = i;
  const int workers = LocalWorkers(o, tasks.size());
  const int ranks = o.cluster ? o.cluster->Size() : 1;
  Progress progress(o.progress, tasks.size(), "suspects");
  std::vector<json> results(tasks.size());
  RunInWorkers(
    tasks,
    workers,
    [&](std::size_t t)
    {
      SetWorkerThreads(workers);
      return TraceOne(job, catalogue, t);
    },
    [&](std::size_t t, const std::string& line)
    {
      json r = ParseJsonBounded(line);
      if (line.empty() || r.is_discarded() || !r.is_object())
        r = ErrorResult("processing", "the worker died on this suspect");
      r["suspect"] = job.inputs[t];
      results[t] = r;
      progress.Step(!r.value("ok", false));
    },
    o.cluster);
  progress.Finish();

  std::size_t accused = 0, failed = 0;
  double sumAccused = 0;
  json rows = json::array();
  std::string csv =
    "suspect,status,model,licensee,false_accusation,best_licensee,best_p_value,error\n";
  std::string md = "# Batch trace: " + job.file + "\n\nFalse-accusation threshold " +
                   json(job.false_accusation).dump() + ", registry " + job.registry + " at head " +
                   catalogue.head + ".\n\n" +
                   "| suspect | model | accused | false-accusation probability | best licensee "
                   "|\n|---|---|---|---|---|\n";
  for (const auto& r : results)
  {
    rows.push_back(r);
    const std::string suspect = r["suspect"];
    if (!r.value("ok", false))
    {
      ++failed;
      csv += Csv(suspect) + ",failed,,,,,," + Csv(r.value("error", "")) + "\n";
      md += "| " + Md(suspect) + " | | failed: " + Md(r.value("error", "")) + " | | |\n";
      continue;
    }
    const bool acc = !r["licensee"].is_null();
    accused += acc ? 1 : 0;
    if (acc)
      sumAccused += r["false_accusation"].get<double>();
    const std::string model = r["model"].is_null() ? "" : r["model"].get<std::string>();
    const std::string who = acc ? r["licensee"].get<std::string>() : "";
    const std::string best =
      r["scores"].empty() ? "" : r["scores"][0]["licensee"].get<std::string>();
    const std::string bestP = r["scores"].empty() ? "" : r["scores"][0]["p_value"].dump();
    csv += Csv(suspect) + "," + (acc ? "accused" : "no licensee") + "," + Csv(model) + "," +
           Csv(who) + "," + r["false_accusation"].dump() + "," + Csv(best) + "," + bestP + ",\n";
    md += "| " + Md(suspect) + " | " + (model.empty() ? "(unknown)" : Md(model)) + " | " +
          (acc ? Md(who) : "no licensee") + " | " + r["false_accusation"].dump() + " | " +
          Md(best) + " |\n";
  }
  const double expected = static_cast<double>(job.inputs.size()) * job.false_accusation;
  md += "\nExpected number of false accusations over these " + std::to_string(job.inputs.size()) +
        " suspects: at most M x threshold = " + json(expected).dump() +
        " (each suspect's probability of accusing any innocent is at most the threshold).\n";
  json report = { { "job", job.file },
    { "kind", "trace" },
    { "registry", job.registry },
    { "registry_head", catalogue.head },
    { "false_accusation_threshold", job.false_accusation },
    { "suspects", rows },
    { "expected_false_accusations_bound", expected } };
  const std::string base = Join(job.out, "trace-report");
  WriteReports(base, report, csv, md);
  BatchOutcome out;
  out.failed = failed;
  out.summary = { { "kind", "trace" },
    { "job", job.file },
    { "registry", job.registry },
    { "registry_head", catalogue.head },
    { "suspects", job.inputs.size() },
    { "accused", accused },
    { "no_licensee", job.inputs.size() - accused - failed },
    { "failed", failed },
    { "expected_false_accusations_bound", expected },
    { "accused_false_accusation_sum", sumAccused },
    { "workers", workers + ranks - 1 },
    { "ranks", ranks },
    { "report", base + ".json" } };
  return out;
}
} // namespace meshmark::batch_detail
