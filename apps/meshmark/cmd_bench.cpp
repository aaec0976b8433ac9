// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark bench: the benchmark runner (bench.cpp, evaluation/benchmark.h).
#include "cmd_support.h"
#include "command.h"

#include "bench.h"

#include <CLI/CLI.hpp>

namespace meshmark::cli
{
namespace
{
class BenchCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("bench",
      "run the benchmark: methods x meshes x operating points x trials x attacks (resumable)");
    Sub->add_option("config", o.config, "benchmark configuration (JSON)")->required();
    Sub->add_option("--out",
      o.out,
      "output folder (cells/, results.*, report.md, plots/); required but with --rebuild-cell");
    Sub->add_option("--jobs", o.jobs, "parallel jobs (default: one per core)")
      ->check(CLI::Range(0, 256));
    Sub->add_option("--rebuild-cell",
      o.rebuild_cell,
      "embed one cell again (its id: a file name under cells/ without .json) and write its "
      "marked mesh to --marked-out: the embedding the cell measured, for a picture");
    Sub->add_option("--marked-out", o.marked_out, "the marked mesh of --rebuild-cell");
    Sub->add_flag("--report-only",
      o.report_only,
      "compute no cell: write the reports from the cells done so far (a partial report says how "
      "many of the configuration's cells it holds)");
    Sub->add_flag("--json", o.json, "print a JSON summary on stdout");
    Sub->add_flag("-q,--quiet", o.quiet, "no progress output");
  }
  int Run() override { return RunBench(o); }
  // Each cell is written as it finishes (the bench resumes from them).
  bool OutputsTogether() const override { return false; }
  bool TracksFiles() const override { return false; }

private:
  BenchOptions o;
};
} // namespace

std::unique_ptr<Command> MakeBenchCommand()
{
  return std::make_unique<BenchCommand>();
}
} // namespace meshmark::cli
