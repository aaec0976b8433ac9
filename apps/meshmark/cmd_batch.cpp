// SPDX-License-Identifier: GPL-3.0-or-later
#include "cmd_catalogue.h"
#include "command.h"

#include "batch.h"
#include "batch_mpi.h"
#include "cli_support.h"
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "description/param_description.h"
#include "formats/file_policy.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "licensee_names.h"
#include "mesh/mesh_types.h"
#include "pipeline.h"
#include "registry.h"
#include "trace.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <sys/stat.h>

namespace meshmark
{
namespace
{
using nlohmann::json;
using namespace cli;

int CmdBatch(const CatalogueOptions& c)
{
  BatchOptions o;
  o.jobs = c.jobs;
  o.progress = !c.quiet;
  o.expect_head = ExpectedHead(c.expectHead);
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
              << r.summary["registry"].get<std::string>() << " at head "
              << r.summary["registry_head"].get<std::string>() << ", report "
              << r.summary["report"].get<std::string>() << "\n";
  else
    std::cout << "batch trace: " << r.summary["suspects"] << " suspects, " << r.summary["accused"]
              << " accused, " << r.summary["no_licensee"] << " with no licensee, "
              << r.summary["failed"] << " failed; expected false accusations at most "
              << r.summary["expected_false_accusations_bound"] << "; registry head "
              << r.summary["registry_head"].get<std::string>() << "; report "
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

class BatchCommand : public cli::Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("batch",
      "run a job file: mark a catalogue for many licensees (kind embed), or trace a folder of "
      "suspects (kind trace); resumable, in parallel workers; exit 5 when some files failed");
    Sub->add_option("job", c.job, "the job file (JSON; docs/batch.md)")->required();
    Sub->add_option("--jobs", c.jobs, "worker processes (default: one per core)")
      ->check(CLI::Range(0, 1024));
    Sub->add_flag("--json", c.json, "print a JSON summary on stdout");
    Sub->add_flag("-q,--quiet", c.quiet, "no progress bar");
    Sub->add_option("--expect-head",
      c.expectHead,
      "refuse a registry whose history does not hold this head (SEQ:DIGEST, as `registry head` "
      "printed it): an older copy of the file put back");
  }
  int Run() override { return CmdBatch(c); }
  // Each copy is written by its worker as it is made (the job resumes).
  bool OutputsTogether() const override { return false; }
  bool ReadsMeshes() const override { return true; }

private:
  CatalogueOptions c;
};
} // namespace

namespace cli
{
std::unique_ptr<Command> MakeBatchCommand()
{
  return std::make_unique<BatchCommand>();
}
} // namespace cli
} // namespace meshmark
