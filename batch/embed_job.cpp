// SPDX-License-Identifier: GPL-3.0-or-later
// An embed job: every model marked for every licensee, the owner's
// reference readings of each model, every copy recorded in the registry,
// the report (docs/batch.md).
#include "batch_detail.h"

#include "calibration.h"
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "mesh/mesh_cleaning.h"
#include "mesh/mesh_types.h"
#include "pipeline.h"
#include "trial_support.h"
#include "worker_pool.h"

#include "vtkMeshMarkEmbedFilter.h"
#include "vtkPolyData.h"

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
struct EmbedWorker
{
  const Job& job;
  const std::vector<LicenseeRow>& licensees; // in the job's order
  std::size_t payload_bits;

  // The pipeline of the model last worked on (reused for its next licensee).
  std::size_t model = static_cast<std::size_t>(-1);
  std::unique_ptr<Pipeline> pipeline;
  ModelRow row;

  std::string OutputExt(const std::string& input) const { return CopyExtension(job, input); }
  std::string Codeword(std::size_t licensee) const
  {
    return BitsToHex(LicenseeCodeword(
      job.key, static_cast<std::size_t>(licensees[licensee].codeword_index), payload_bits));
  }
  bool Private() const { return !GetMethod(job.method).blind; }

  // The pipeline and the model's row for model m (kept while the worker
  // stays on that model). output and record: the first task's files.
  void Prepare(std::size_t m, const std::string& record, const std::string& output)
  {
    if (m == model && pipeline)
      return;
    pipeline.reset();
    model = m;
    const std::string& name = job.inputs[m];
    const std::string input = Join(job.dir, name);
    json opts = job.options;
    const bool merge = opts.contains("merge_points");
    opts.erase("merge_points"); // the sanitizer's and the restore's, not the method's
    if (!record.empty())
      opts["record"] = record;
    const Variables v = { { "input", input },
      { "method", job.method },
      { "key", job.key },
      { "options", JsonText(opts) },
      { "payload", Codeword(0) },
      { "output", output },
      { "merge_points", merge ? "true" : "false" } };
    pipeline = std::make_unique<Pipeline>(ShippedPipeline("embed-copy"), v);
    if (job.target_mrms > 0)
    {
      // One strength per model, calibrated with the first codeword,
      // whoever the worker serves first: the same in every run.
      pipeline->SetParameter("embed", "payload", Codeword(0));
      CalibratePipelineToMrms(*pipeline, job.target_mrms);
    }
    pipeline->UpdateChecked("sanitize");
    const ShapeSummary s = SummarizeShape(
      vtkPolyData::SafeDownCast(pipeline->Stage("sanitize")->GetOutputDataObject(0)));
    const std::string bytes = ReadFileBytes(input);
    row = ModelRow{ name,
      Sha256Hex(bytes),
      static_cast<std::int64_t>(bytes.size()),
      s.vertices,
      s.faces,
      s.diagonal,
      s.area,
      s.DescriptorJson() };
  }

  template<typename F>
  json Guarded(F&& work)
  {
    try
    {
      return work();
    }
    catch (const RunError& e)
    {
      pipeline.reset(); // a failed model is read again for its next task
      return ErrorResult(e.kind == RunError::Input    ? "input"
                         : e.kind == RunError::Output ? "output"
                                                      : "processing",
        e.what());
    }
    catch (const InputError& e)
    {
      pipeline.reset();
      return ErrorResult("input", e.what());
    }
    catch (const OutputError& e)
    {
      pipeline.reset();
      return ErrorResult("output", e.what());
    }
    catch (const FilePolicyError& e)
    {
      pipeline.reset();
      return ErrorResult("output", e.what());
    }
    catch (const std::exception& e)
    {
      pipeline.reset();
      return ErrorResult("processing", e.what());
    }
  }

  // The owner's reference readings of model m (blind methods): the model
  // marked as its copies are (same options and strength) with the
  // reference pattern and with its complement, as raw bits (no error
  // correction), each read back from the marked (sanitized) mesh. Nothing
  // is written.
  json RunReference(std::size_t m)
  {
    return Guarded(
      [&]
      {
        const std::string& name = job.inputs[m];
        Prepare(m, "", CopyPath(job.out, name, licensees.front().name, OutputExt(name)));
        const MethodDescription& method = GetMethod(job.method);
        const std::string options = JsonText(job.options);
        const std::size_t bits = std::stoul(job.options["bits"].get<std::string>());
        ReferenceRow ref{ name, job.method, options, {}, {} };
        pipeline->SetParameter("embed", "ecc", "false");
        for (const bool complement : { false, true })
        {
          pipeline->SetParameter("embed", "payload", ReferencePatternHex(bits, complement));
          pipeline->UpdateChecked("embed");
          auto* marked =
            vtkPolyData::SafeDownCast(pipeline->Stage("embed")->GetOutputDataObject(0));
          auto soft =
            ReadSoftValues(method, ExtractionOptions(method, options), job.key, "", marked).front();
          (complement ? ref.complement : ref.pattern) = soft;
        }
        pipeline->SetParameter("embed", "ecc", job.options["ecc"].get<std::string>());
        return json{ { "ok", true }, { "model", row }, { "reference", ref } };
      });
  }

  json Run(std::size_t task)
  {
    if (task >= job.inputs.size() * licensees.size())
      return RunReference(task - job.inputs.size() * licensees.size());
    const std::size_t m = task / licensees.size(), l = task % licensees.size();
    const std::string& name = job.inputs[m];
    const std::string input = Join(job.dir, name);
    const std::string& who = licensees[l].name;
    // Registered relative to the registry's folder (so that a trace finds
    // the records wherever the tree is moved with its registry).
    const std::string output = CopyPath(job.out, name, who, OutputExt(name));
    const std::string record = Private() ? CopyPath(job.out, name, who, ".record.json") : "";
    const std::string base = Dirname(job.registry);
    const std::string outName = RelativePath(output, base);
    const std::string recName = record.empty() ? "" : RelativePath(record, base);
    return Guarded(
      [&]
      {
        RunFiles task; // the model and the copy's files, checked and then forgotten
        MakeDirs(Dirname(output), job.out);
        Prepare(m, record, output);
        pipeline->SetParameter("embed", "payload", Codeword(l));
        pipeline->SetParameter("writer", "file", output);
        if (!record.empty())
          pipeline->SetParameter("embed", "record", record);
        {
          OutputGroup group;
          pipeline->Run(false);
          group.Commit();
        }
        auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(pipeline->Stage("embed"));
        CopyRow copy;
        copy.model = name;
        copy.licensee = who;
        copy.method = job.method;
        copy.options = JsonText(job.options);
        copy.strength = e->GetStrengthUsed();
        copy.unreached_bits = e->GetUnreachedBits();
        copy.codeword = Codeword(l);
        copy.output = outName;
        copy.output_sha256 = Sha256Hex(ReadFileBytes(output));
        copy.record = recName;
        copy.record_sha256 = record.empty() ? "" : Sha256Hex(ReadFileBytes(record));
        json result{ { "ok", true }, { "model", row }, { "copy", copy } };
        const SeamGaps seams = trials::OpenedSeams(
          vtkPolyData::SafeDownCast(pipeline->Stage("sanitize")->GetOutputDataObject(0)),
          vtkPolyData::SafeDownCast(e->GetOutputDataObject(0)));
        if (seams.opened > 0)
          result["seams_opened"] = { { "vertices", seams.opened },
            { "widest_percent", seams.widest } };
        return result;
      });
  }
};

void EmbedWorkerDeleter::operator()(EmbedWorker* w) const
{
  delete w;
}

EmbedWorkerPtr MakeEmbedWorker(const Job& job, const std::vector<LicenseeRow>& licensees)
{
  return EmbedWorkerPtr(new EmbedWorker{ job, licensees, PayloadBits(job) });
}

std::string RunEmbedTask(EmbedWorker& worker, std::size_t t)
{
  return JsonText(worker.Run(t));
}

namespace
{
// Rank 0's preparation of an embed job: the output tree checked, the
// registry opened, the job's licensees registered (in the job's order).
// A job refused here leaves nothing made but the registry's folder.
json PrepareEmbed(const Job& job,
  const BatchOptions& o,
  std::unique_ptr<Registry>& registryPtr,
  std::vector<LicenseeRow>& all)
{
  const std::string out = RealLocation(job.out);
  for (const auto& in : job.inputs)
  {
    const std::string r = RealLocation(Join(job.dir, in));
    if (r.compare(0, out.size() + 1, out + "/") == 0)
      throw JobError("job file: the output folder " + job.out + " holds the input " + in +
                     ": give \"out\" a folder of its own");
  }
  if (!IsFolder(Dirname(job.registry)))
    MakeDirs(Dirname(job.registry));
  registryPtr = OpenJobRegistry(job, o, true);
  // The codeword indices the job's new licensees would get, checked
  // before any is registered.
  const std::size_t payload = PayloadBits(job);
  {
    std::set<std::string> registered;
    for (const auto& l : registryPtr->Licensees())
      registered.insert(l.name);
    std::size_t count = registered.size();
    for (const auto& n : job.licensees)
      count += registered.count(n) ? 0 : 1;
    if (count > MaxLicensees(payload))
      throw JobError("job file: the registry would hold " + std::to_string(count) + " licensees; " +
                     std::to_string(payload) + " payload bits serve at most " +
                     std::to_string(MaxLicensees(payload)));
  }
  try
  {
    all = registryPtr->AddLicensees(job.licensees);
  }
  catch (const std::invalid_argument& e)
  {
    throw JobError(std::string("job file: ") + e.what());
  }
  MakeDirs(job.out);
  std::map<std::string, LicenseeRow> byName;
  for (const auto& l : all)
    byName[l.name] = l;
  std::vector<LicenseeRow> licensees;
  for (const auto& n : job.licensees)
    licensees.push_back(byName.at(n));
  for (const auto& l : licensees)
    if (static_cast<std::size_t>(l.codeword_index) >= MaxLicensees(payload))
      throw JobError("job file: the registry already holds " + std::to_string(all.size()) +
                     " licensees; " + std::to_string(payload) + " payload bits serve at most " +
                     std::to_string(MaxLicensees(payload)));

  return { { "licensees", LicenseesJson(licensees) } };
}
} // namespace

BatchOutcome RunEmbedJob(const Job& job, const BatchOptions& o)
{
  // The job's files: what it reads (the job file, the key, the registry)
  // and, once the output tree is there, every output confined to it.
  RunFiles files;
  DeclareInputFile(job.file, "the job file");
  DeclareKeyFile(job.key_file);
  DeclareInputFile(job.registry, "the registry");
  std::unique_ptr<Registry> registryPtr;
  std::vector<LicenseeRow> all;
  const json setup = ShareSetup(o.cluster, [&] { return PrepareEmbed(job, o, registryPtr, all); });
  Registry& registry = *registryPtr;
  files.ConfineOutputsTo(job.out);
  const std::vector<LicenseeRow> licensees = LicenseesFromJson(setup["licensees"]);
  const std::size_t payload = PayloadBits(job);
  EmbedWorker worker{ job, licensees, payload };
  const std::string options = JsonText(job.options);
  // Resume: a copy is done when the registry has it, the model is
  // unchanged and the file on disk is the one registered.
  std::vector<std::size_t> tasks;
  std::size_t skipped = 0;
  std::map<std::string, std::string> inputSha;
  for (std::size_t m = 0; m < job.inputs.size(); ++m)
  {
    const auto model = registry.FindModel(job.inputs[m]);
    for (std::size_t l = 0; l < licensees.size(); ++l)
    {
      const std::size_t t = m * licensees.size() + l;
      std::optional<CopyRow> c;
      if (model)
        c = registry.FindCopy(job.inputs[m], licensees[l].name, job.method, options);
      bool done = false;
      if (c)
      {
        try
        {
          if (!inputSha.count(job.inputs[m]))
            inputSha[job.inputs[m]] = Sha256Hex(ReadFileBytes(Join(job.dir, job.inputs[m])));
          // The registered files, read through the input policy: regular
          // files in the output tree (a link put there is not followed).
          auto registered = [&](const std::string& rel)
          {
            const std::string path = Join(Dirname(job.registry), rel);
            CheckInputFile(path, job.out, "the registered copy", false);
            return Sha256Hex(ReadFileBytes(path));
          };
          done = inputSha[job.inputs[m]] == model->sha256 &&
                 registered(c->output) == c->output_sha256 &&
                 (c->record.empty() || registered(c->record) == c->record_sha256);
        }
        catch (const FilePolicyError&)
        {
          done = false;
        }
        catch (const InputError&)
        {
          done = false;
        }
      }
      if (done)
        ++skipped;
      else
        tasks.push_back(t);
    }
  }
  // The owner's reference readings, one task per model (blind methods):
  // done when registered for this model, method and options and the
  // model is unchanged. Each goes before its model's copies, so that the
  // worker that takes it goes on with the same pipeline.
  std::size_t referencesMade = 0, referencesDone = 0;
  if (GetMethod(job.method).blind && !licensees.empty())
  {
    std::vector<std::size_t> ordered;
    std::size_t next = 0;
    for (std::size_t m = 0; m < job.inputs.size(); ++m)
    {
      const auto model = registry.FindModel(job.inputs[m]);
      bool done = false;
      if (model && registry.FindReference(job.inputs[m], job.method, options, ""))
      {
        try
        {
          if (!inputSha.count(job.inputs[m]))
            inputSha[job.inputs[m]] = Sha256Hex(ReadFileBytes(Join(job.dir, job.inputs[m])));
          done = inputSha[job.inputs[m]] == model->sha256;
        }
        catch (const InputError&)
        {
        }
      }
      if (done)
        ++referencesDone;
      else
        ordered.push_back(job.inputs.size() * licensees.size() + m);
      while (next < tasks.size() && tasks[next] < (m + 1) * licensees.size())
        ordered.push_back(tasks[next++]);
    }
    tasks = ordered;
  }
  const std::size_t copyTasks = job.inputs.size() * licensees.size();

  const int workers = LocalWorkers(o, tasks.size());
  const int ranks = o.cluster ? o.cluster->Size() : 1;
  Progress progress(o.progress,
    static_cast<std::size_t>(
      std::count_if(tasks.begin(), tasks.end(), [&](std::size_t t) { return t < copyTasks; })),
    "copies");
  std::map<std::size_t, json> failures;
  std::set<std::size_t> warnedSeams; // models whose opened seams were reported
  std::size_t made = 0;
  RunInWorkers(
    tasks,
    workers,
    [&](std::size_t t)
    {
      SetWorkerThreads(workers);
      return JsonText(worker.Run(t));
    },
    [&](std::size_t t, const std::string& line)
    {
      json r = ParseJsonBounded(line);
      if (line.empty() || r.is_discarded() || !r.is_object())
        r = ErrorResult("processing", "the worker died on this copy");
      if (r.value("ok", false) && r.contains("seams_opened") && r["seams_opened"].is_object() &&
          warnedSeams.insert(t / std::max<std::size_t>(1, licensees.size())).second)
        std::cerr << "meshmark: warning: " << job.inputs[t / licensees.size()] << ": "
                  << trials::OpenedSeamsText(r["seams_opened"].value("vertices", std::size_t{ 0 }),
                       r["seams_opened"].value("widest_percent", 0.0))
                  << "; \"merge_points\": true in the job closes them\n";
      if (r.value("ok", false))
      {
        ModelRow model;
        CopyRow copy;
        ReferenceRow reference;
        try
        {
          model = r.at("model").get<ModelRow>();
          if (t < copyTasks)
            copy = r.at("copy").get<CopyRow>();
          else
            reference = r.at("reference").get<ReferenceRow>();
        }
        catch (const json::exception&)
        {
          r = ErrorResult("processing", "a worker's result is malformed");
        }
        try
        {
          if (r.value("ok", false) && t >= copyTasks)
          {
            registry.RecordReference(model, reference);
            ++referencesMade;
          }
          else if (r.value("ok", false))
          {
            registry.RecordCopy(model, copy); // after the file's rename: see docs/batch.md
            ++made;
          }
        }
        catch (const RegistryError& e)
        {
          r = ErrorResult("input", e.what());
        }
      }
      if (!r.value("ok", false))
      {
        if (t >= copyTasks)
        {
          r["model"] = job.inputs[t - copyTasks];
          r["reference_readings"] = true;
        }
        else
        {
          r["model"] = job.inputs[t / licensees.size()];
          r["licensee"] = licensees[t % licensees.size()].name;
        }
        failures[t] = r;
      }
      if (t < copyTasks)
        progress.Step(!r.value("ok", false));
    },
    o.cluster);
  progress.Finish();

  // The report: the registry's state of this job's copies (the same after
  // a resumed run as after an uninterrupted one) and the failures.
  json rows = json::array();
  std::string csv = "model,licensee,status,output,output_sha256,strength,unreached_bits,error\n";
  std::string md =
    "# Batch embed: " + job.file + "\n\nMethod " + job.method + ", options " + options +
    (job.target_mrms > 0 ? ", target MRMS " + std::to_string(job.target_mrms) + " %" : "") + "; " +
    std::to_string(job.inputs.size()) + " models x " + std::to_string(licensees.size()) +
    " licensees.\n\n" +
    "| model | licensee | status | output | strength | unreached bits "
    "|\n|---|---|---|---|---|---|\n";
  std::map<std::string, std::size_t> failedModels;
  for (std::size_t m = 0; m < job.inputs.size(); ++m)
    for (std::size_t l = 0; l < licensees.size(); ++l)
    {
      const std::size_t t = m * licensees.size() + l;
      auto f = failures.find(t);
      if (f != failures.end())
      {
        failedModels[job.inputs[m]]++;
        rows.push_back({ { "model", job.inputs[m] },
          { "licensee", licensees[l].name },
          { "status", "failed" },
          { "error", f->second["error"] },
          { "error_kind", f->second["kind"] } });
        csv += Csv(job.inputs[m]) + "," + Csv(licensees[l].name) + ",failed,,,,," +
               Csv(f->second["error"].get<std::string>()) + "\n";
        md += "| " + Md(job.inputs[m]) + " | " + Md(licensees[l].name) +
              " | failed: " + Md(f->second["error"].get<std::string>()) + " | | | |\n";
        continue;
      }
      const auto c = registry.FindCopy(job.inputs[m], licensees[l].name, job.method, options);
      if (!c)
        continue;
      rows.push_back({ { "model", c->model },
        { "licensee", c->licensee },
        { "status", "issued" },
        { "output", c->output },
        { "output_sha256", c->output_sha256 },
        { "strength", c->strength },
        { "unreached_bits", c->unreached_bits },
        { "codeword", c->codeword } });
      csv += Csv(c->model) + "," + Csv(c->licensee) + ",issued," + Csv(c->output) + "," +
             c->output_sha256 + "," + json(c->strength).dump() + "," +
             std::to_string(c->unreached_bits) + ",\n";
      md += "| " + Md(c->model) + " | " + Md(c->licensee) + " | issued | " + Md(c->output) + " | " +
            json(c->strength).dump() + " | " + std::to_string(c->unreached_bits) + " |\n";
    }
  std::size_t minDistance =
    MinimumDistance(job.key, licensees.size() > 0 ? all.size() : 0, payload);
  // The owner's reference readings (blind methods), from the registry.
  json refRows = json::array();
  if (GetMethod(job.method).blind)
  {
    std::size_t registered = 0;
    std::string failedText;
    for (std::size_t m = 0; m < job.inputs.size(); ++m)
    {
      auto f = failures.find(copyTasks + m);
      if (f != failures.end())
      {
        refRows.push_back(
          { { "model", job.inputs[m] }, { "status", "failed" }, { "error", f->second["error"] } });
        failedText += (failedText.empty() ? "" : "; ") + Md(job.inputs[m]) + ": " +
                      Md(f->second["error"].get<std::string>());
      }
      else if (registry.FindReference(job.inputs[m], job.method, options, ""))
      {
        refRows.push_back({ { "model", job.inputs[m] }, { "status", "registered" } });
        ++registered;
      }
    }
    md += "\nReference readings (tracing's thresholds): " + std::to_string(registered) + " of " +
          std::to_string(job.inputs.size()) + " models registered" +
          (failedText.empty() ? "" : "; failed: " + failedText) + ".\n";
  }
  md += "\nCodewords: " + std::to_string(payload) + " payload bits, " + std::to_string(all.size()) +
        " licensees in the registry, minimum Hamming distance " + std::to_string(minDistance) +
        ".\n\nRegistry head after the job: " + registry.Head().Text() +
        " (publish it where nobody else can write: `--expect-head` refuses an older registry).\n";
  json report = { { "job", job.file },
    { "kind", "embed" },
    { "method", job.method },
    { "options", job.options },
    { "registry", job.registry },
    { "registry_head", registry.Head().Text() },
    { "models", job.inputs.size() },
    { "licensees", licensees.size() },
    { "payload_bits", payload },
    { "codeword_min_distance", minDistance },
    { "copies", rows },
    { "reference_readings", refRows } };
  if (job.target_mrms > 0)
    report["target_mrms_percent"] = job.target_mrms;
  const std::string base = Join(job.out, "batch-report");
  WriteReports(base, report, csv, md);

  BatchOutcome out;
  out.failed = failures.size();
  json failedJson = json::array();
  for (const auto& f : failures)
    failedJson.push_back(f.second);
  out.summary = { { "kind", "embed" },
    { "job", job.file },
    { "registry", job.registry },
    { "registry_head", registry.Head().Text() },
    { "copies_total", job.inputs.size() * licensees.size() },
    { "copies_made", made },
    { "copies_already_done", skipped },
    { "copies_failed",
      static_cast<std::size_t>(std::count_if(
        failures.begin(), failures.end(), [&](const auto& f) { return f.first < copyTasks; })) },
    { "reference_readings_made", referencesMade },
    { "reference_readings_already_done", referencesDone },
    { "reference_readings_failed",
      static_cast<std::size_t>(std::count_if(
        failures.begin(), failures.end(), [&](const auto& f) { return f.first >= copyTasks; })) },
    { "workers", workers + ranks - 1 },
    { "ranks", ranks },
    { "payload_bits", payload },
    { "codeword_min_distance", minDistance },
    { "report", base + ".json" },
    { "failures", failedJson } };
  return out;
}
} // namespace meshmark::batch_detail
