// SPDX-License-Identifier: GPL-3.0-or-later
// One subcommand of meshmark: its options on the command line and its run,
// each in a file of its own (cmd_<name>.cpp); main.cpp adds them all,
// parses, and runs the one chosen.
#pragma once

#include "formats/mesh_readers.h"

#include <memory>
#include <string>
#include <vector>

namespace CLI
{
class App;
}

namespace meshmark::cli
{
class Command
{
public:
  virtual ~Command() = default;
  /// Adds the subcommand and its options to app.
  virtual void Add(CLI::App& app) = 0;
  /// Runs it from its parsed options; returns the exit code (throws
  /// CliError, OutputError and the like, which main reports).
  virtual int Run() = 0;
  /// The subcommand, once added.
  CLI::App* App() const { return Sub; }
  /// Whether the user chose it.
  bool Chosen() const;
  /// Whether the run's outputs appear together at its end (OutputGroup),
  /// or as it goes (the bench's cells, a batch's copies).
  virtual bool OutputsTogether() const { return true; }
  /// Whether the run keeps a ledger of its files for the output policy
  /// (RunFiles): not the bench and the trials, which write many files into
  /// their own folder.
  virtual bool TracksFiles() const { return true; }
  /// Whether it reads meshes: it then takes --max-vertices and --max-gz-size.
  virtual bool ReadsMeshes() const { return false; }

protected:
  CLI::App* Sub = nullptr;
};

/// The command line as given (main sets it; render runs itself again
/// under xvfb-run with it).
void SetCommandLine(int argc, char** argv);
const std::vector<std::string>& CommandLine();

/// Every subcommand, in the order --help lists them.
std::vector<std::unique_ptr<Command>> AllCommands();

std::unique_ptr<Command> MakeEmbedCommand();
std::unique_ptr<Command> MakeExtractCommand();
std::unique_ptr<Command> MakeMethodsCommand();
std::unique_ptr<Command> MakeStagesCommand();
std::unique_ptr<Command> MakeInfoCommand();
std::unique_ptr<Command> MakeRunCommand();
std::unique_ptr<Command> MakeAttackCommand();
std::unique_ptr<Command> MakeCompareCommand();
std::unique_ptr<Command> MakeRenderCommand();
std::unique_ptr<Command> MakeNullTrialsCommand();
std::unique_ptr<Command> MakeBatchCommand();
std::unique_ptr<Command> MakeTraceCommand();
std::unique_ptr<Command> MakeTraceTrialsCommand();
std::unique_ptr<Command> MakeRegistryCommand();
std::unique_ptr<Command> MakeBenchCommand();
std::unique_ptr<Command> MakeCodesCommand();
} // namespace meshmark::cli
