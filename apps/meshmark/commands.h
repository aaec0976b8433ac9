// SPDX-License-Identifier: GPL-3.0-or-later
// The meshmark command's subcommands, apart from their option parsing
// (main.cpp, the one translation unit with CLI11): each Cmd function runs
// one subcommand from its parsed options and returns the exit code.
#pragma once

#include "description/method_description.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace CLI
{
class Option;
}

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
  double targetMrms = 0;                      // embed: calibrate the strength to this MRMS (%)
  bool keepStructure = false;                 // embed: the copy keeps the input's cells and arrays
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

int CmdEmbed(const Common& o,
  const MarkOptions& m,
  std::string payloadHex,
  const std::string& message);
int CmdExtract(const Common& o,
  const MarkOptions& m,
  const std::string& expect,
  const std::string& expectMessage,
  const std::string& falseAlarm);
int CmdMethods(bool json);
int CmdStages(bool json, bool xml);
int CmdInfo(const Common& o, bool mergePoints);
int CmdRun(const Common& o, const std::string& file, const std::vector<std::string>& sets);
int CmdCompare(const Common& o,
  const std::string& reference,
  const std::string& distorted,
  int samples);
int CmdAttack(const Common& o,
  const std::vector<std::string>& specs,
  std::uint64_t seed,
  bool list,
  const std::string& with);
} // namespace meshmark::cli
