// SPDX-License-Identifier: GPL-3.0-or-later
#include "batch_cli.h"

#include "batch.h"
#include "batch_mpi.h"
#include "cli_support.h"
#include "licensee_codes.h"
#include "mesh_types.h"
#include "param_description.h"
#include "pipeline.h"
#include "registry.h"
#include "safe_output.h"
#include "text.h"
#include "trace.h"

#include <iostream>

namespace meshmark
{
namespace
{
using nlohmann::json;

Registry OpenRegistry(const std::string& file, const std::string& key)
{
  if (file.empty())
    throw CliError(kExitUsage, "give --registry FILE");
  try
  {
    return Registry(file, key, false);
  }
  catch (const RegistryError& e)
  {
    throw CliError(kExitInput, e.what());
  }
}

int CmdBatch(const CatalogueCommands& c)
{
  BatchOptions o;
  o.jobs = c.jobs;
  o.progress = !c.quiet;
  // Under mpirun: rank 0 schedules and reports, the others serve it (the
  // cluster's end releases them and finalises MPI, errors included).
  std::unique_ptr<Cluster> cluster;
  try
  {
    cluster = StartCluster();
  }
  catch (const std::runtime_error& e)
  {
    throw CliError(kExitUsage, e.what());
  }
  o.cluster = cluster.get();
  if (cluster && cluster->Rank() != 0)
    o.progress = false;
  BatchOutcome r;
  try
  {
    r = RunBatchJob(c.job, o);
  }
  catch (const JobError& e)
  {
    throw CliError(kExitUsage, e.what());
  }
  catch (const InputError& e)
  {
    throw CliError(kExitInput, e.what());
  }
  catch (const RegistryError& e)
  {
    throw CliError(kExitInput, e.what());
  }
  if (cluster && cluster->Rank() != 0)
    return kExitOk; // rank 0 reports
  if (c.json)
    PrintJson(r.summary);
  else if (r.summary["kind"] == "embed")
    std::cout << "batch embed: " << r.summary["copies_made"] << " copies made, "
              << r.summary["copies_already_done"] << " already done, " << r.summary["copies_failed"]
              << " failed (" << r.summary["workers"] << " workers); registry "
              << r.summary["registry"].get<std::string>() << ", report "
              << r.summary["report"].get<std::string>() << "\n";
  else
    std::cout << "batch trace: " << r.summary["suspects"] << " suspects, " << r.summary["accused"]
              << " accused, " << r.summary["no_licensee"] << " with no licensee, "
              << r.summary["failed"] << " failed; expected false accusations at most "
              << r.summary["expected_false_accusations_bound"] << "; report "
              << r.summary["report"].get<std::string>() << "\n";
  if (r.failed > 0)
  {
    for (const auto& f : r.summary.value("failures", json::array()))
      std::cerr << "meshmark: batch: " << f.value("model", "") << " for " << f.value("licensee", "")
                << ": " << f.value("error", "") << "\n";
    return kExitPartial;
  }
  return kExitOk;
}

int CmdTrace(const CatalogueCommands& c)
{
  const std::string key = ResolveKey(c.keyFile, c.key);
  Registry reg = OpenRegistry(c.registryFile, key);
  double fa = kDefaultFalseAccusation;
  if (!c.falseAccusation.empty())
  {
    fa = ParseNumber(c.falseAccusation);
    if (!(fa > 0 && fa < 1))
      throw CliError(kExitUsage, "--false-accusation must be in (0, 1)");
  }
  TraceResult r;
  try
  {
    r = TraceSuspect(c.input, TraceCatalogue::From(reg), key, fa);
  }
  catch (const RunError& e)
  {
    throw CliError(e.kind == RunError::Input ? kExitInput : kExitFailure, e.what());
  }
  catch (const PipelineError& e)
  {
    throw CliError(kExitFailure, e.what());
  }
  if (c.json)
  {
    PrintJson(r.ToJson());
    return kExitOk;
  }
  std::cout << "model:    " << (r.model ? *r.model : "(not identified)") << "\n";
  if (r.licensee)
    std::cout << "licensee: " << *r.licensee << " (false-accusation probability "
              << r.false_accusation << " <= " << fa << ")\n";
  else
    std::cout << "licensee: none accused (best: "
              << (r.scores.empty() ? "none" : r.scores.front().licensee)
              << ", false-accusation probability " << r.false_accusation << " > " << fa << ")\n";
  for (const auto& s : r.scores)
    std::cout << "  " << s.licensee << ": " << s.agreeing_bits << " of " << s.bits
              << " bits agree, p " << s.p_value << " (" << s.method
              << (s.references ? ", the model's reference thresholds" : "") << ")\n";
  for (const auto& s : r.skipped)
    std::cout << "  not tried: " << s << "\n";
  return kExitOk;
}

int CmdRegistry(const CatalogueCommands& c)
{
  const std::string key = ResolveKey(c.keyFile, c.key);
  Registry reg = OpenRegistry(c.registryFile, key);
  const json all = reg.Export();
  if (*c.exportCmd)
  {
    if (c.out.empty() || c.out == "-")
      std::cout << JsonText(all, 2) << "\n";
    else
      WriteFileAtomically(c.out, JsonText(all, 2) + "\n");
    return kExitOk;
  }
  if (*c.list)
  {
    if (c.json)
    {
      json j = { { "models", json::array() },
        { "licensees", json::array() },
        { "copies", all["copies"].size() },
        { "reference_readings", all["reference_readings"].size() } };
      for (const auto& m : all["models"])
        j["models"].push_back(m["name"]);
      for (const auto& l : all["licensees"])
        j["licensees"].push_back(l["name"]);
      PrintJson(j);
      return kExitOk;
    }
    std::cout << all["models"].size() << " models, " << all["licensees"].size() << " licensees, "
              << all["copies"].size() << " copies issued, " << all["reference_readings"].size()
              << " reference readings\nmodels:\n";
    for (const auto& m : all["models"])
      std::cout << "  " << m["name"].get<std::string>() << "  (" << m["vertices"]
                << " vertices, sha256 " << m["sha256"].get<std::string>().substr(0, 16) << "...)\n";
    std::cout << "licensees:\n";
    for (const auto& l : all["licensees"])
      std::cout << "  " << l["name"].get<std::string>() << "\n";
    return kExitOk;
  }
  // show NAME: a model's or a licensee's copies.
  json copies = json::array();
  bool known = false;
  for (const auto& m : all["models"])
    known = known || m["name"] == c.name;
  for (const auto& l : all["licensees"])
    known = known || l["name"] == c.name;
  if (!known)
    throw CliError(kExitUsage, "no model or licensee named '" + c.name + "' in the registry");
  for (const auto& cp : all["copies"])
    if (cp["model"] == c.name || cp["licensee"] == c.name)
      copies.push_back(cp);
  if (c.json)
    PrintJson({ { "name", c.name }, { "copies", copies } });
  else
    for (const auto& cp : copies)
      std::cout << cp["model"].get<std::string>() << " -> " << cp["licensee"].get<std::string>()
                << ": " << cp["output"].get<std::string>() << " ("
                << cp["method"].get<std::string>() << ", strength " << cp["strength"]
                << ", codeword " << cp["codeword"].get<std::string>() << ")\n";
  return kExitOk;
}
} // namespace

void AddCatalogueCommands(CLI::App& app, CatalogueCommands& c)
{
  c.batch = app.add_subcommand("batch",
    "run a job file: mark a catalogue for many licensees (kind embed), or trace a folder of "
    "suspects (kind trace); resumable, in parallel workers; exit 5 when some files failed");
  c.batch->add_option("job", c.job, "the job file (JSON; README \"Batch\")")->required();
  c.batch->add_option("--jobs", c.jobs, "worker processes (default: one per core)")
    ->check(CLI::Range(0, 1024));
  c.batch->add_flag("--json", c.json, "print a JSON summary on stdout");
  c.batch->add_flag("-q,--quiet", c.quiet, "no progress bar");

  c.trace = app.add_subcommand("trace",
    "trace a suspect copy to the licensee it was issued to, with the probability of accusing an "
    "innocent");
  c.trace->add_option("-i,--input", c.input, "the suspect mesh")->required();
  c.trace->add_option("--registry", c.registryFile, "the registry (SQLite)")->required();
  c.trace->add_option("--key-file", c.keyFile, "the key file");
  c.trace->add_option("--key", c.key, "the key (visible to other users: prefer --key-file)");
  c.trace->add_option("--false-accusation",
    c.falseAccusation,
    "accuse only when the probability that an innocent scores as well is at most this (default "
    "1e-6)");
  c.trace->add_flag("--json", c.json, "print one JSON object on stdout");
  c.trace->add_flag("-q,--quiet", c.quiet, "no progress output");

  c.traceTrials = app.add_subcommand("trace-trials",
    "validate tracing: suspects marked for nobody, for one licensee or averaged from two, after "
    "the protocol attacks; measures the false-accusation rates against the bound");
  c.traceTrials->add_option("--method", c.trials.method, "a blind method")->required();
  c.traceTrials->add_option("--trials", c.trials.trials, "trials (default 3000)")
    ->check(CLI::Range(1, 100000000));
  c.traceTrials->add_option("--mesh-dir", c.trials.mesh_dir, "folder of meshes")->required();
  c.traceTrials->add_option("--meshes", c.trials.meshes, "only these meshes of --mesh-dir");
  c.traceTrials->add_option("--licensees", c.trials.licensees, "licensees (default 50)")
    ->check(CLI::Range(3, 4096));
  c.traceTrials->add_option("--bits", c.trials.bits, "payload bits (default 64)")
    ->check(CLI::Range(8, 4096));
  c.traceTrials->add_option("--seed", c.trials.seed, "seed of the trials (default 1)");
  c.traceTrials->add_option("--jobs", c.trials.jobs, "parallel jobs (default: one per core)")
    ->check(CLI::Range(0, 256));
  c.traceTrials->add_option("--out", c.trials.out, "report folder")->required();
  c.traceTrials->add_flag("-q,--quiet", c.trials.quiet, "no progress output");
  c.traceTrials->add_flag("--blind-thresholds",
    c.trials.blind_thresholds,
    "score the soft values against the threshold 0, without the reference readings");

  c.registry = app.add_subcommand("registry", "read the licensee registry");
  c.registry->require_subcommand(1);
  c.list = c.registry->add_subcommand("list", "the models and licensees");
  c.show = c.registry->add_subcommand("show", "the copies of a model or of a licensee");
  c.show->add_option("name", c.name, "a model or licensee name")->required();
  c.exportCmd = c.registry->add_subcommand("export", "every table, as JSON, in key order");
  c.exportCmd->add_option("-o,--output", c.out, "write it to this file (default: stdout)");
  for (CLI::App* s : { c.list, c.show, c.exportCmd })
  {
    s->add_option("--registry", c.registryFile, "the registry (SQLite)")->required();
    s->add_option("--key-file", c.keyFile, "the key file");
    s->add_option("--key", c.key, "the key (visible to other users: prefer --key-file)");
    if (s != c.exportCmd)
      s->add_flag("--json", c.json, "print one JSON object on stdout");
  }
}

bool CatalogueCommands::Chosen() const
{
  return *batch || *trace || *registry || *traceTrials;
}

int CatalogueCommands::Run() const
{
  if (*batch)
    return CmdBatch(*this);
  if (*trace)
    return CmdTrace(*this);
  if (*traceTrials)
  {
    RunTraceTrials(trials);
    return kExitOk;
  }
  return CmdRegistry(*this);
}
} // namespace meshmark
