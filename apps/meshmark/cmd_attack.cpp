// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark attack: the benchmark's attacks, in order, as a pipeline.
#include "cmd_support.h"
#include "command.h"

#include "attack_protocol.h"
#include "formats/file_policy.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <iostream>

namespace meshmark::cli
{
namespace
{
int CmdAttack(const Common& o,
  const std::vector<std::string>& specs,
  std::uint64_t seed,
  bool list,
  const std::string& with)
{
  if (list)
  {
    nlohmann::json j = nlohmann::json::array();
    for (const auto* table : { &AttackTable(), &DeploymentAttacks(), &CollusionAttacks() })
      for (const auto& a : *table)
      {
        const bool two = AttackTakesSecondCopy(a);
        j.push_back({ { "name", a.name },
          { "unit", std::string(a.unit) + (two ? " (the other copy: --with FILE)" : "") },
          { "levels", a.levels } });
        if (!o.json)
          std::cout << a.name << "  unit: " << j.back()["unit"].get<std::string>()
                    << "  levels: " << a.levels << "\n";
      }
    if (o.json)
      PrintJson(j);
    return kExitOk;
  }
  if (o.input.empty() || o.output.empty() || specs.empty())
    throw CliError(kExitUsage, "attack needs NAME[:LEVEL] ..., -i IN and -o OUT (or --list)");
  Setup(o);
  CheckOutputExtension(o.output);
  DeclareInputFile(o.input, "the input mesh");
  DeclareInputFile(with, "the other copy (--with)");
  CheckOutputFile(o.output, "the output");
  nlohmann::json stages = nlohmann::json::array();
  if (!with.empty()) // the other copy of a collusion (average), read first
  {
    stages.push_back(
      { { "id", "with-reader" }, { "type", "read" }, { "params", { { "file", with } } } });
    stages.push_back({ { "id", "with-sanitize" }, { "type", "sanitize" } });
  }
  stages.push_back(
    { { "id", "reader" }, { "type", "read" }, { "params", { { "file", o.input } } } });
  stages.push_back({ { "id", "sanitize" }, { "type", "sanitize" } });
  int n = 0;
  for (const auto& spec : specs)
  {
    const auto colon = spec.find(':');
    const std::string name = spec.substr(0, colon);
    const std::string level = colon == std::string::npos ? "" : spec.substr(colon + 1);
    const AttackSpec* a = FindAttack(name);
    if (!a)
      throw CliError(kExitUsage, "unknown attack '" + name + "' (see meshmark attack --list)");
    nlohmann::json params = nlohmann::json::object();
    for (const auto& kv : AttackParamsOrDefault(*a, level, seed + static_cast<std::uint64_t>(n)))
      params[kv.first] = kv.second;
    nlohmann::json stage = { { "id", "attack" + std::to_string(++n) + "-" + name },
      { "type", a->stage },
      { "params", params } };
    if (AttackTakesSecondCopy(*a))
    {
      // Collusion: the chain so far with the other copy (--with).
      if (with.empty())
        throw CliError(kExitUsage, name + " needs the other copy: --with FILE");
      stage["input"] = { stages.back()["id"], "with-sanitize" };
    }
    stages.push_back(stage);
  }
  stages.push_back(
    { { "id", "writer" }, { "type", "write" }, { "params", { { "file", o.output } } } });
  Pipeline p = [&]
  {
    try
    {
      return Pipeline({ { "name", "attack" }, { "stages", stages } }, {});
    }
    catch (const PipelineError& e)
    {
      throw CliError(kExitUsage, e.what());
    }
  }();
  RunPipeline(p, o);
  if (o.json)
    PrintJson({ { "input", o.input },
      { "output", o.output },
      { "attacks", specs },
      { "seed", seed },
      { "version", MESHMARK_VERSION } });
  else if (!o.quiet)
    std::cerr << "attacked " << o.input << " -> " << o.output << "\n";
  return kExitOk;
}

class AttackCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("attack", "apply benchmark attacks in order: NAME[:LEVEL] ...");
    Sub->add_option("attacks", specs, "attacks, e.g. noise:0.3 similarity reorder");
    Sub->add_option("-i,--input", o.input, "input mesh file");
    Sub->add_option("-o,--output", o.output, "output mesh file");
    Sub->add_option("--seed", seed, "seed of the attacks' randomness (default 0)");
    Sub->add_flag("--list", list, "list the attacks, their units and the protocol's levels");
    Sub->add_option("--with",
      with,
      "an attack of two copies (collusion: average): the other licensee's copy of the same "
      "model, e.g. average --with b.vtp");
    Sub->add_flag("--json", o.json, "print JSON on stdout");
    Sub->add_flag("-q,--quiet", o.quiet, "no progress output");
  }
  int Run() override { return CmdAttack(o, specs, seed, list, with); }
  bool ReadsMeshes() const override { return true; }

private:
  Common o;
  std::vector<std::string> specs;
  std::uint64_t seed = 0;
  bool list = false;
  std::string with;
};
} // namespace

std::unique_ptr<Command> MakeAttackCommand()
{
  return std::make_unique<AttackCommand>();
}
} // namespace meshmark::cli
