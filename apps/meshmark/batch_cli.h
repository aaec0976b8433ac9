// SPDX-License-Identifier: GPL-3.0-or-later
// The catalogue commands: batch (embed for many licensees, trace many
// suspects), trace (one suspect) and registry (list, show, export).
#pragma once

#include "trace_trials.h"

#include <CLI/CLI.hpp>

#include <string>

namespace meshmark
{
struct CatalogueCommands
{
  CLI::App* batch = nullptr;
  CLI::App* trace = nullptr;
  CLI::App* registry = nullptr;
  CLI::App* list = nullptr;
  CLI::App* show = nullptr;
  CLI::App* exportCmd = nullptr;
  CLI::App* traceTrials = nullptr;
  TraceTrialOptions trials;

  std::string job;
  int jobs = 0;
  bool json = false, quiet = false;
  std::string input, registryFile, keyFile, key;
  std::string falseAccusation;
  std::string name, out;

  /// True if one of them was chosen.
  bool Chosen() const;
  /// Runs the chosen one; returns the exit code (throws CliError).
  int Run() const;
};

/// Adds batch, trace, registry and trace-trials to the command line.
void AddCatalogueCommands(CLI::App& app, CatalogueCommands& c);
} // namespace meshmark
