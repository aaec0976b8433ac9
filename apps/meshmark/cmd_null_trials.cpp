// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark null-trials: the detection p-value's validation
// (evaluation/null_trials.h).
#include "cmd_support.h"
#include "command.h"

#include "null_trials.h"

#include <CLI/CLI.hpp>

namespace meshmark::cli
{
namespace
{
class NullTrialsCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("null-trials",
      "validate the detection p-value: extractions from meshes without the mark (unmarked, "
      "attacked, marked under another key, payload or method), and marked copies after every "
      "protocol attack; writes a report (KS test, rates against the nominal ones, QQ plot, ROC)");
    Sub->add_option("--method", o.method, "the method")
      ->required()
      ->check(CLI::IsMember(MethodNameList()));
    Sub->add_option("--trials", o.trials, "null trials (default 10000)")
      ->check(CLI::Range(1, 100000000));
    Sub->add_option("--mesh-dir", o.mesh_dir, "folder of meshes (every one is used)")->required();
    Sub->add_option("--meshes", o.meshes, "only these meshes of --mesh-dir");
    Sub->add_option("--positive-meshes",
      o.positive_meshes,
      "meshes of --mesh-dir to mark and attack for the detection rates and the ROC");
    Sub->add_option("--bits", o.bits, "raw bits N (default 64)")->check(CLI::Range(8, 4096));
    Sub->add_option("--seed", o.seed, "seed of the trials (default 1)");
    Sub->add_option("--jobs", o.jobs, "parallel jobs (default: one per core)")
      ->check(CLI::Range(0, 256));
    Sub->add_option("--out", o.out, "report folder")->required();
    Sub->add_flag("-q,--quiet", o.quiet, "no progress output");
  }
  int Run() override
  {
    RunNullTrials(o);
    return kExitOk;
  }
  bool OutputsTogether() const override { return false; }
  bool TracksFiles() const override { return false; }

private:
  NullTrialOptions o;
};
} // namespace

std::unique_ptr<Command> MakeNullTrialsCommand()
{
  return std::make_unique<NullTrialsCommand>();
}
} // namespace meshmark::cli
