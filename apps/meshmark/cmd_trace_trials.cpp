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
#include "trace_trials.h"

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

class TraceTrialsCommand : public cli::Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("trace-trials",
      "validate tracing: suspects marked for nobody, for one licensee or averaged from two, after "
      "the protocol attacks; measures the false-accusation rates against the bound");
    Sub->add_option("--method", trials.method, "a blind method")->required();
    Sub->add_option("--trials", trials.trials, "trials (default 3000)")
      ->check(CLI::Range(1, 100000000));
    Sub->add_option("--mesh-dir", trials.mesh_dir, "folder of meshes")->required();
    Sub->add_option("--meshes", trials.meshes, "only these meshes of --mesh-dir");
    Sub->add_option("--licensees", trials.licensees, "licensees (default 50)")
      ->check(CLI::Range(3, 1 << 20));
    Sub->add_option("--bits", trials.bits, "payload bits (default 64)")->check(CLI::Range(8, 4096));
    Sub->add_option("--seed", trials.seed, "seed of the trials (default 1)");
    Sub->add_option("--jobs", trials.jobs, "parallel jobs (default: one per core)")
      ->check(CLI::Range(0, 256));
    Sub->add_option("--out", trials.out, "report folder")->required();
    Sub->add_flag("-q,--quiet", trials.quiet, "no progress output");
    Sub->add_flag("--blind-thresholds",
      trials.blind_thresholds,
      "score the soft values against the threshold 0, without the reference readings");
  }
  int Run() override
  {
    RunTraceTrials(trials);
    return kExitOk;
  }
  bool OutputsTogether() const override { return false; }
  bool TracksFiles() const override { return false; }

private:
  CatalogueOptions c;
  TraceTrialOptions trials;
};
} // namespace

namespace cli
{
std::unique_ptr<Command> MakeTraceTrialsCommand()
{
  return std::make_unique<TraceTrialsCommand>();
}
} // namespace cli
} // namespace meshmark
