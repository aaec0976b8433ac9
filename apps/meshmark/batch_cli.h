// SPDX-License-Identifier: GPL-3.0-or-later
// The catalogue commands: batch (embed for many licensees, trace many
// suspects), trace (one suspect) and registry (list, show, export, head,
// upgrade, rotate).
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
  CLI::App* head = nullptr;
  CLI::App* upgrade = nullptr;
  CLI::App* rotate = nullptr;
  CLI::App* traceTrials = nullptr;
  TraceTrialOptions trials;

  std::string job;
  int jobs = 0;
  bool json = false, quiet = false;
  std::string input, registryFile, keyFile, key;
  std::vector<std::string> keyFiles; // trace: the registry's key and older ones
  std::string newKeyFile;            // registry rotate
  std::string expectHead;            // batch, trace: --expect-head SEQ:DIGEST
  std::string evidence;              // trace --evidence DIR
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
