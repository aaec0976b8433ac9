// SPDX-License-Identifier: GPL-3.0-or-later
// What the meshmark command's subcommands share (cmd_<name>.cpp each: its
// options and its run): the common options and the methods' options
// generated from their descriptions, and the steps every run takes
// (build a shipped pipeline, run it, report its stages' times).
#pragma once

#include "calibration.h"
#include "cli_support.h"
#include "description/method_description.h"
#include "pipeline.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace CLI
{
class App;
class Option;
} // namespace CLI

class vtkMeshMarkExtractFilter;

namespace meshmark::cli
{
struct Common
{
  std::string input, output, inspect;
  bool json = false;
  bool quiet = false;
  int threads = 0;
  std::string keyFile, key;
};

// The options of every method, generated from their descriptions: each
// parameter once (its flag, type, default, domain and help), checked
// against the chosen method after parsing.
struct MarkOptions
{
  ParamUse use = ParamUse::Embed;
  std::string method;
  int bits = 64;
  bool ecc = false;
  std::string strength;
  bool mergePoints = false;
  double targetMrms = 0;      // embed: calibrate the strength to this MRMS (%)
  bool keepStructure = false; // embed: the copy keeps the input's cells and arrays
  bool sanitized = false;     // embed: the sanitized triangle mesh even in the input's own format
  std::map<std::string, CLI::Option*> option; // by parameter name
  std::map<std::string, std::string> text;
  std::map<std::string, bool> flag;
  CLI::Option* bitsOption = nullptr;
  CLI::Option* strengthOption = nullptr;

  const MethodDescription& Method() const { return GetMethod(method); }
  /// Whether the user gave this parameter, --bits, --strength (main.cpp:
  /// CLI11 knows).
  bool Given(const std::string& name) const;
  bool BitsGiven() const;
  bool StrengthGiven() const;
  std::string Value(const std::string& name) const
  {
    auto f = flag.find(name);
    if (f != flag.end())
      return f->second ? "true" : "false";
    return text.at(name);
  }
};

// The methods' names, for the --method checks.
std::vector<std::string> MethodNameList();
bool Applies(const MethodParam& p, ParamUse use);
/// " (default ...; domain)" for a parameter's help, or "".
std::string DefaultText(const ParamDescription& p);

/// -i/--input (and -o/--output), --json, -q, --threads.
void AddCommon(CLI::App* c, Common& o, bool output);
/// --key-file, --key.
void AddKey(CLI::App* c, Common& o);
/// --method, --bits, --ecc, --strength, --merge-points and every method
/// parameter that applies to use.
void AddMark(CLI::App* c, MarkOptions& m, ParamUse use);

/// The chosen method's options as one JSON object (the pipelines'
/// "options"), every value checked by its description. Throws CliError.
nlohmann::json MethodOptionsJson(const MarkOptions& m);
/// The shipped pipelines' variables for a method's embedding or extraction.
Variables MarkVariables(const Common& o, const MarkOptions& m, const std::string& key);
/// The thread count (--threads).
void Setup(const Common& o);
CliError ToCliError(const RunError& e);
/// Runs p, its RunError as the command's; prints its warnings.
void RunPipeline(Pipeline& p, const Common& o);
/// A shipped pipeline; its PipelineError as a usage error.
Pipeline Build(const std::string& name, const Variables& v);
double Seconds(std::chrono::steady_clock::time_point t0);
/// The strength that puts the mark just under an MRMS budget.
Calibration CalibrateToMrms(Pipeline& p, const Common& o, double target);
/// Each stage's own wall time in the last run, for --json.
nlohmann::json StageSecondsJson(const Pipeline& p);
/// An extraction's results, all from the filter (extract --json, run).
nlohmann::json ExtractResultJson(vtkMeshMarkExtractFilter* x);
/// A parameter's description as JSON (methods --json, stages --json).
nlohmann::json ParamJson(const ParamDescription& p);
} // namespace meshmark::cli
