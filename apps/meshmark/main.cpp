// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark: embed, extract and inspect 3D mesh watermarks from the shell.
// Thin by design: every subcommand is a Command of its own (cmd_<name>.cpp:
// its options and its run); main adds them, parses, and runs the one
// chosen inside the run's guards (outputs together or not at all, the file
// ledger, the signals), reporting its errors with their exit codes.
#include "cli_support.h"
#include "command.h"
#include "evaluation_error.h"
#include "formats/file_policy.h"
#include "formats/mesh_readers.h"
#include "formats/safe_output.h"

#include "vtkMeshMarkOutputWindow.h"
#include "vtkMeshMarkReader.h"

#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <optional>
#include <string>

using namespace meshmark;
using namespace meshmark::cli;

namespace
{
// Limits on what a reader accepts (every reader of the run).
struct ReadLimitOptions
{
  long long maxVertices = static_cast<long long>(ReadLimits::kDefaultMaxVertices);
  long long maxGzMiB = static_cast<long long>(ReadLimits::kDefaultMaxExpandedMiB);
};

void AddReadLimits(CLI::App* c, ReadLimitOptions& l)
{
  c->add_option("--max-vertices",
     l.maxVertices,
     "refuse a mesh file declaring more vertices than this, before reading it (default " +
       std::to_string(l.maxVertices) + ")")
    ->check(CLI::Range(1LL, static_cast<long long>(ReadLimits::kLargestMaxVertices)));
  c->add_option("--max-gz-size",
     l.maxGzMiB,
     "refuse a gzip file expanding to more than this many MiB (default " +
       std::to_string(l.maxGzMiB) + ")")
    ->check(CLI::Range(1LL, static_cast<long long>(ReadLimits::kLargestMaxExpandedMiB)));
}

// Runs the chosen command: its outputs renamed together once it succeeded
// (or as it goes), its files in the ledger of the output policy.
int RunChosen(Command& c)
{
  std::optional<OutputGroup> outputs;
  if (c.OutputsTogether())
    outputs.emplace();
  std::optional<RunFiles> files;
  if (c.TracksFiles())
    files.emplace();
  const int rc = c.Run();
  if (rc == kExitOk && outputs)
    outputs->Commit();
  return rc;
}
} // namespace

int main(int argc, char** argv)
{
  vtkMeshMarkOutputWindow::Install();
  SetCommandLine(argc, argv);
  CLI::App app{ "meshmark " MESHMARK_VERSION
                ": robust invisible watermarks in the geometry of 3D triangle meshes" };
  app.require_subcommand(1);
  app.set_version_flag("--version", MESHMARK_VERSION);
  app.footer("Exit codes: 0 ok, 1 processing failure, 2 usage error, 3 bad input, 4 output not "
             "written, 5 batch: some files failed.\nKeys: --key-file FILE or MESHMARK_KEY.");
  const std::vector<std::unique_ptr<Command>> commands = AllCommands();
  ReadLimitOptions limits;
  for (const auto& c : commands)
  {
    c->Add(app);
    if (c->ReadsMeshes())
      AddReadLimits(c->App(), limits);
  }
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    const int r = app.exit(e);
    return r == 0 ? kExitOk : kExitUsage;
  }

  vtkMeshMarkReader::SetDefaultLimits(limits.maxVertices, limits.maxGzMiB);
  // An interrupt removes the temporary files; a file-size limit is an
  // error to report (exit 4), not a signal.
  InstallTempFileCleanup();
  std::signal(SIGXFSZ, SIG_IGN);
  try
  {
    for (const auto& c : commands)
      if (c->Chosen())
        return RunChosen(*c);
  }
  catch (const OutputError& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return kExitOutput;
  }
  catch (const CliError& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return e.code;
  }
  catch (const EvaluationError& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return static_cast<int>(e.kind);
  }
  catch (const std::invalid_argument& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return kExitUsage;
  }
  catch (const std::exception& e)
  {
    std::cerr << "meshmark: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitUsage;
}
