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
#include "formats/companions.h"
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
  Calibration calibration; // the model's, with "target_mrms"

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
      calibration = CalibratePipelineToMrms(*pipeline, job.target_mrms);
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
        // An OBJ copy gets its model's .mtl and textures beside it, a glTF
        // copy its images and the buffers it does not rewrite. They are
        // staged first, in the copy's group (the pipeline's run puts them in
        // place with the copy): a companion refused leaves no copy.
        json companionProblems = json::array();
        {
          OutputGroup group;
          if (MeshExtension(output) == MeshExtension(name))
            for (const Companion& c : CopyCompanions(input, output))
              if (!c.problem.empty())
                companionProblems.push_back({ { "name", c.name }, { "problem", c.problem } });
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
        if (!companionProblems.empty())
          result["companion_problems"] = companionProblems;
        if (job.target_mrms > 0)
        {
          result["mrms_percent"] = calibration.distortion;
          const std::string shortfall = CalibrationShortfall(calibration, job.target_mrms);
          if (!shortfall.empty())
            result["calibration_shortfall"] = shortfall;
        }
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

namespace
{
// What an embed job reads once its setup is shared: the registry, the
// licensees in the job's order, the payload bits and the options' text.
struct EmbedContext
{
  const Job& job;
  Registry& registry;
  const std::vector<LicenseeRow>& licensees;
  std::size_t payload;
  std::string options;
  std::size_t CopyTasks() const { return job.inputs.size() * licensees.size(); }
  // With "target_mrms": the MRMS (%) each model's calibration reached.
  std::map<std::string, double> mrms_reached;
  // The sha256 of a model's input file, read once.
  std::map<std::string, std::string> input_sha;
  const std::string& InputSha(const std::string& input)
  {
    if (!input_sha.count(input))
      input_sha[input] = Sha256Hex(ReadFileBytes(Join(job.dir, input)));
    return input_sha[input];
  }
};

// The tasks still to do: copies (t < CopyTasks(): model t / licensees,
// licensee t % licensees) and reference readings (CopyTasks() + model).
struct EmbedPlan
{
  std::vector<std::size_t> tasks;
  std::size_t copies_done = 0, references_done = 0;
};

// Resume: a copy is done when the registry has it, the model is unchanged
// and the file on disk is the one registered.
bool CopyDone(EmbedContext& c, const ModelRow& model, const CopyRow& copy, const std::string& input)
{
  try
  {
    // The registered files, read through the input policy: regular files in
    // the output tree (a link put there is not followed).
    auto registered = [&](const std::string& rel)
    {
      const std::string path = Join(Dirname(c.job.registry), rel);
      CheckInputFile(path, c.job.out, "the registered copy", false);
      return Sha256Hex(ReadFileBytes(path));
    };
    return c.InputSha(input) == model.sha256 && registered(copy.output) == copy.output_sha256 &&
           (copy.record.empty() || registered(copy.record) == copy.record_sha256);
  }
  catch (const FilePolicyError&)
  {
    return false;
  }
  catch (const InputError&)
  {
    return false;
  }
}

// A model's reference readings are done when registered for this model,
// method and options and the model is unchanged.
bool ReferenceDone(EmbedContext& c, const std::string& input)
{
  const auto model = c.registry.FindModel(input);
  if (!model || !c.registry.FindReference(input, c.job.method, c.options, ""))
    return false;
  try
  {
    return c.InputSha(input) == model->sha256;
  }
  catch (const InputError&)
  {
    return false;
  }
}

EmbedPlan PlanEmbed(EmbedContext& c)
{
  const Job& job = c.job;
  const std::size_t n = c.licensees.size();
  EmbedPlan plan;
  for (std::size_t m = 0; m < job.inputs.size(); ++m)
  {
    const auto model = c.registry.FindModel(job.inputs[m]);
    for (std::size_t l = 0; l < n; ++l)
    {
      std::optional<CopyRow> copy;
      if (model)
        copy = c.registry.FindCopy(job.inputs[m], c.licensees[l].name, job.method, c.options);
      if (copy && CopyDone(c, *model, *copy, job.inputs[m]))
        ++plan.copies_done;
      else
        plan.tasks.push_back(m * n + l);
    }
  }
  // The owner's reference readings, one task per model (blind methods).
  // Each goes before its model's copies, so that the worker that takes it
  // goes on with the same pipeline.
  if (GetMethod(job.method).blind && n > 0)
  {
    std::vector<std::size_t> ordered;
    std::size_t next = 0;
    for (std::size_t m = 0; m < job.inputs.size(); ++m)
    {
      if (ReferenceDone(c, job.inputs[m]))
        ++plan.references_done;
      else
        ordered.push_back(c.CopyTasks() + m);
      while (next < plan.tasks.size() && plan.tasks[next] < (m + 1) * n)
        ordered.push_back(plan.tasks[next++]);
    }
    plan.tasks = ordered;
  }
  return plan;
}

// The workers' results, recorded in the registry as they come.
class EmbedResults
{
public:
  explicit EmbedResults(EmbedContext& c)
    : C(c)
  {
  }

  void Take(std::size_t t, const std::string& line)
  {
    json r = ParseJsonBounded(line);
    if (line.empty() || r.is_discarded() || !r.is_object())
      r = ErrorResult("processing", "the worker died on this copy");
    const std::size_t n = C.licensees.size();
    if (r.value("ok", false) && r.contains("seams_opened") && r["seams_opened"].is_object() &&
        WarnedSeams.insert(t / std::max<std::size_t>(1, n)).second)
      std::cerr << "meshmark: warning: " << C.job.inputs[t / n] << ": "
                << trials::OpenedSeamsText(r["seams_opened"].value("vertices", std::size_t{ 0 }),
                     r["seams_opened"].value("widest_percent", 0.0))
                << "; \"merge_points\": true in the job closes them\n";
    if (r.value("ok", false) && r.contains("companion_problems") &&
        r["companion_problems"].is_array() &&
        WarnedCompanions.insert(t / std::max<std::size_t>(1, n)).second)
      for (const auto& c : r["companion_problems"])
        if (c.is_object())
          std::cerr << "meshmark: warning: " << C.job.inputs[t / n] << ": "
                    << c.value("name", std::string())
                    << " not beside its copies: " << c.value("problem", std::string()) << "\n";
    if (r.value("ok", false) && t < C.CopyTasks() && r.contains("mrms_percent") &&
        r["mrms_percent"].is_number())
      C.mrms_reached[C.job.inputs[t / n]] = r["mrms_percent"].get<double>();
    if (r.value("ok", false) && r.contains("calibration_shortfall") &&
        r["calibration_shortfall"].is_string() &&
        WarnedShortfall.insert(t / std::max<std::size_t>(1, n)).second)
      std::cerr << "meshmark: warning: " << C.job.inputs[t / n] << ": "
                << r["calibration_shortfall"].get<std::string>() << "\n";
    if (r.value("ok", false))
      Record(t, r);
    if (!r.value("ok", false))
    {
      if (t >= C.CopyTasks())
      {
        r["model"] = C.job.inputs[t - C.CopyTasks()];
        r["reference_readings"] = true;
      }
      else
      {
        r["model"] = C.job.inputs[t / n];
        r["licensee"] = C.licensees[t % n].name;
      }
      Failures[t] = r;
    }
  }

  std::map<std::size_t, json> Failures;
  std::size_t Made = 0, ReferencesMade = 0;

private:
  // A worker's copy or reference readings into the registry (r becomes an
  // error result if that fails).
  void Record(std::size_t t, json& r)
  {
    ModelRow model;
    CopyRow copy;
    ReferenceRow reference;
    try
    {
      model = r.at("model").get<ModelRow>();
      if (t < C.CopyTasks())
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
      if (r.value("ok", false) && t >= C.CopyTasks())
      {
        C.registry.RecordReference(model, reference);
        ++ReferencesMade;
      }
      else if (r.value("ok", false))
      {
        C.registry.RecordCopy(model, copy); // after the file's rename: see docs/batch.md
        ++Made;
      }
    }
    catch (const RegistryError& e)
    {
      r = ErrorResult("input", e.what());
    }
  }

  EmbedContext& C;
  std::set<std::size_t> WarnedSeams;      // models whose opened seams were reported
  std::set<std::size_t> WarnedCompanions; // models whose missing companions were reported
  std::set<std::size_t> WarnedShortfall;  // models calibrated below their target reported
};

// The report's rows of the job's copies: the registry's state of them (the
// same after a resumed run as after an uninterrupted one) and the failures.
struct ReportRows
{
  json rows = json::array();
  std::string csv, md;
};

ReportRows CopyReportRows(EmbedContext& c, const std::map<std::size_t, json>& failures)
{
  const Job& job = c.job;
  const bool calibrated = job.target_mrms > 0;
  ReportRows out;
  out.csv =
    "model,licensee,status,output,output_sha256,strength,unreached_bits,mrms_percent,error\n";
  out.md = std::string("| model | licensee | status | output | strength | unreached bits ") +
           (calibrated ? "| MRMS % (target " + NumberText(job.target_mrms) + ") " : "") + "|\n" +
           (calibrated ? "|---|---|---|---|---|---|---|\n" : "|---|---|---|---|---|---|\n");
  for (std::size_t m = 0; m < job.inputs.size(); ++m)
    for (std::size_t l = 0; l < c.licensees.size(); ++l)
    {
      const std::string& licensee = c.licensees[l].name;
      auto f = failures.find(m * c.licensees.size() + l);
      if (f != failures.end())
      {
        const std::string error = f->second["error"].get<std::string>();
        out.rows.push_back({ { "model", job.inputs[m] },
          { "licensee", licensee },
          { "status", "failed" },
          { "error", f->second["error"] },
          { "error_kind", f->second["kind"] } });
        out.csv += Csv(job.inputs[m]) + "," + Csv(licensee) + ",failed,,,,,," + Csv(error) + "\n";
        out.md += "| " + Md(job.inputs[m]) + " | " + Md(licensee) + " | failed: " + Md(error) +
                  (calibrated ? " | | | | |\n" : " | | | |\n");
        continue;
      }
      const auto r = c.registry.FindCopy(job.inputs[m], licensee, job.method, c.options);
      if (!r)
        continue;
      // The MRMS the model's calibration reached (copies made by this run).
      const auto reached = c.mrms_reached.find(r->model);
      const std::string mrms =
        reached != c.mrms_reached.end() ? NumberText(reached->second) : std::string();
      json row = { { "model", r->model },
        { "licensee", r->licensee },
        { "status", "issued" },
        { "output", r->output },
        { "output_sha256", r->output_sha256 },
        { "strength", r->strength },
        { "unreached_bits", r->unreached_bits },
        { "codeword", r->codeword } };
      if (reached != c.mrms_reached.end())
        row["mrms_percent"] = reached->second;
      out.rows.push_back(row);
      out.csv += Csv(r->model) + "," + Csv(r->licensee) + ",issued," + Csv(r->output) + "," +
                 r->output_sha256 + "," + json(r->strength).dump() + "," +
                 std::to_string(r->unreached_bits) + "," + mrms + ",\n";
      out.md +=
        "| " + Md(r->model) + " | " + Md(r->licensee) + " | issued | " + Md(r->output) + " | " +
        json(r->strength).dump() + " | " + std::to_string(r->unreached_bits) +
        (calibrated ? " | " + (mrms.empty() ? std::string("(an earlier run)") : mrms) : "") +
        " |\n";
    }
  return out;
}

// The owner's reference readings (blind methods), from the registry: the
// rows, and the report's line about them.
json ReferenceReportRows(EmbedContext& c,
  const std::map<std::size_t, json>& failures,
  std::string& md)
{
  json rows = json::array();
  if (!GetMethod(c.job.method).blind)
    return rows;
  std::size_t registered = 0;
  std::string failedText;
  for (std::size_t m = 0; m < c.job.inputs.size(); ++m)
  {
    auto f = failures.find(c.CopyTasks() + m);
    if (f != failures.end())
    {
      rows.push_back(
        { { "model", c.job.inputs[m] }, { "status", "failed" }, { "error", f->second["error"] } });
      failedText += (failedText.empty() ? "" : "; ") + Md(c.job.inputs[m]) + ": " +
                    Md(f->second["error"].get<std::string>());
    }
    else if (c.registry.FindReference(c.job.inputs[m], c.job.method, c.options, ""))
    {
      rows.push_back({ { "model", c.job.inputs[m] }, { "status", "registered" } });
      ++registered;
    }
  }
  md += "\nReference readings (tracing's thresholds): " + std::to_string(registered) + " of " +
        std::to_string(c.job.inputs.size()) + " models registered" +
        (failedText.empty() ? "" : "; failed: " + failedText) + ".\n";
  return rows;
}

// The files a glob matched that are not models, as a line of the report.
std::string NotModelsText(const Job& job)
{
  if (job.not_models.empty())
    return "";
  std::string t = "Not models (matched by a glob of \"inputs\", left out): ";
  for (std::size_t i = 0; i < job.not_models.size(); ++i)
    t += (i ? ", " : "") + Md(job.not_models[i]);
  return t + ".\n\n";
}

// batch-report.{json,csv,md}; returns its base path.
std::string WriteEmbedReport(EmbedContext& c,
  const std::map<std::size_t, json>& failures,
  std::size_t registered_licensees,
  std::size_t min_distance)
{
  const Job& job = c.job;
  ReportRows copies = CopyReportRows(c, failures);
  std::string md =
    "# Batch embed: " + job.file + "\n\nMethod " + job.method + ", options " + c.options +
    (job.target_mrms > 0 ? ", target MRMS " + std::to_string(job.target_mrms) + " %" : "") + "; " +
    std::to_string(job.inputs.size()) + " models x " + std::to_string(c.licensees.size()) +
    " licensees.\n\n" + NotModelsText(job) + copies.md;
  const json references = ReferenceReportRows(c, failures, md);
  md += "\nCodewords: " + std::to_string(c.payload) + " payload bits (code " + kLicenseeCodeName +
        "), " + std::to_string(registered_licensees) +
        " licensees in the registry, minimum Hamming distance " + std::to_string(min_distance) +
        ".\n\nRegistry head after the job: " + c.registry.Head().Text() +
        " (publish it where nobody else can write: `--expect-head` refuses an older registry).\n";
  json report = { { "job", job.file },
    { "kind", "embed" },
    { "method", job.method },
    { "options", job.options },
    { "registry", job.registry },
    { "registry_head", c.registry.Head().Text() },
    { "models", job.inputs.size() },
    { "licensees", c.licensees.size() },
    { "payload_bits", c.payload },
    { "codeword_min_distance", min_distance },
    { "licensee_code", kLicenseeCodeName },
    { "copies", copies.rows },
    { "reference_readings", references } };
  if (job.target_mrms > 0)
    report["target_mrms_percent"] = job.target_mrms;
  if (!job.not_models.empty())
    report["not_models"] = job.not_models;
  const std::string base = Join(job.out, "batch-report");
  WriteReports(base, report, copies.csv, md);
  return base;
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
  files.ConfineOutputsTo(job.out);
  const std::vector<LicenseeRow> licensees = LicenseesFromJson(setup["licensees"]);
  EmbedContext c{ job, *registryPtr, licensees, PayloadBits(job), JsonText(job.options), {} };
  EmbedPlan plan = PlanEmbed(c);
  const std::size_t copyTasks = c.CopyTasks();
  // The largest models first (by file size), each model's tasks in their
  // order: a worker keeps to one model, so the last model to start is a
  // small one and the workers finish together.
  auto modelOf = [&](std::size_t t)
  { return t < copyTasks ? t / licensees.size() : t - copyTasks; };
  {
    std::vector<std::uint64_t> bytes(job.inputs.size(), 0);
    for (std::size_t m = 0; m < job.inputs.size(); ++m)
    {
      struct stat st;
      if (::stat(Join(job.dir, job.inputs[m]).c_str(), &st) == 0)
        bytes[m] = static_cast<std::uint64_t>(st.st_size);
    }
    std::stable_sort(plan.tasks.begin(),
      plan.tasks.end(),
      [&](std::size_t a, std::size_t b)
      {
        const std::size_t ma = modelOf(a), mb = modelOf(b);
        return bytes[ma] != bytes[mb] ? bytes[ma] > bytes[mb] : ma < mb;
      });
  }

  EmbedWorker worker{ job, licensees, c.payload };
  const int workers = LocalWorkers(o, plan.tasks.size());
  const int ranks = o.cluster ? o.cluster->Size() : 1;
  Progress progress(o.progress,
    static_cast<std::size_t>(std::count_if(
      plan.tasks.begin(), plan.tasks.end(), [&](std::size_t t) { return t < copyTasks; })),
    "copies");
  EmbedResults results(c);
  RunInWorkers(
    plan.tasks,
    workers,
    [&](std::size_t t)
    {
      SetWorkerThreads(workers);
      return JsonText(worker.Run(t));
    },
    [&](std::size_t t, const std::string& line)
    {
      results.Take(t, line);
      if (t < copyTasks)
        progress.Step(results.Failures.count(t) > 0);
    },
    o.cluster,
    modelOf); // a worker stays on one model (its pipeline and calibration kept)
  progress.Finish();

  const std::map<std::size_t, json>& failures = results.Failures;
  const std::size_t minDistance =
    MinimumDistance(job.key, licensees.size() > 0 ? all.size() : 0, c.payload);
  const std::string base = WriteEmbedReport(c, failures, all.size(), minDistance);

  BatchOutcome out;
  out.failed = failures.size();
  json failedJson = json::array();
  for (const auto& f : failures)
    failedJson.push_back(f.second);
  auto failedOf = [&](bool references)
  {
    return static_cast<std::size_t>(std::count_if(failures.begin(),
      failures.end(),
      [&](const auto& f) { return (f.first >= copyTasks) == references; }));
  };
  out.summary = { { "kind", "embed" },
    { "job", job.file },
    { "registry", job.registry },
    { "registry_head", c.registry.Head().Text() },
    { "copies_total", copyTasks },
    { "copies_made", results.Made },
    { "copies_already_done", plan.copies_done },
    { "copies_failed", failedOf(false) },
    { "reference_readings_made", results.ReferencesMade },
    { "reference_readings_already_done", plan.references_done },
    { "reference_readings_failed", failedOf(true) },
    { "workers", workers + ranks - 1 },
    { "ranks", ranks },
    { "payload_bits", c.payload },
    { "codeword_min_distance", minDistance },
    { "report", base + ".json" },
    { "failures", failedJson } };
  if (!job.not_models.empty())
    out.summary["not_models"] = job.not_models;
  return out;
}
} // namespace meshmark::batch_detail
