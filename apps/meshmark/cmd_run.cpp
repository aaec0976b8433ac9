// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark run: run a pipeline described in JSON.
#include "cmd_support.h"
#include "command.h"

#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/text.h"

#include "vtkMeshMarkExtractFilter.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <set>

namespace meshmark::cli
{
namespace
{
// A pipeline file is a few kilobytes; 16 MiB is far beyond any.
constexpr std::uint64_t kMaxPipelineFileBytes = std::uint64_t(16) << 20;

int CmdRun(const Common& o, const std::string& file, const std::vector<std::string>& sets)
{
  Setup(o);
  std::string text;
  try
  {
    text = ReadFileBytes(file, kMaxPipelineFileBytes);
  }
  catch (const InputError& e)
  {
    throw CliError(kExitInput, std::string(e.what()) + " (the pipeline file)");
  }
  std::string why;
  const nlohmann::json desc = ParseJsonBounded(text, kMaxJsonDepth, &why);
  if (desc.is_discarded())
    throw CliError(kExitUsage, file + ": not valid JSON (" + why + ")");
  DeclareInputFile(file, "the pipeline file");
  DeclareKeyFile(o.keyFile);
  Variables v;
  const std::set<std::string> used = VariablesUsed(desc);
  for (const auto& s : sets)
  {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw CliError(kExitUsage, "--set expects NAME=VALUE, got '" + s + "'");
    const std::string name = s.substr(0, eq);
    // A variable the pipeline never uses is a mistake (a parameter meant to
    // go elsewhere, as strength in embed.json's options): it would be
    // ignored and the run would succeed with the default.
    if (!used.count(name) || name == "key")
    {
      std::string list;
      for (const auto& u : used)
        if (u != "key")
          list += (list.empty() ? "" : ", ") + u;
      throw CliError(kExitUsage,
        "--set " + name + ": " + file + " uses no variable '" + name + "'" +
          (name == "key" ? " settable with --set (give --key-file)" : "") +
          " (it uses: " + (list.empty() ? "none" : list) + ")");
    }
    v[name] = s.substr(eq + 1);
  }
  if (!o.keyFile.empty() || !o.key.empty() || std::getenv("MESHMARK_KEY"))
    v["key"] = ResolveKey(o.keyFile, o.key);
  Pipeline p = [&]
  {
    try
    {
      return Pipeline(desc, v);
    }
    catch (const PipelineError& e)
    {
      throw CliError(kExitUsage, file + ": " + e.what());
    }
    catch (const RunError& e)
    {
      throw CliError(kExitInput, file + ": " + e.what());
    }
  }();
  RunPipeline(p, o);
  nlohmann::json j = { { "pipeline", p.Name() },
    { "stages", p.StageIds() },
    { "stage_seconds", StageSecondsJson(p) },
    { "version", MESHMARK_VERSION } };
  nlohmann::json results = nlohmann::json::object();
  for (const auto& id : p.StageIds())
    if (auto* x = vtkMeshMarkExtractFilter::SafeDownCast(p.Stage(id)))
      results[id] = ExtractResultJson(x);
  if (!results.empty())
    j["extracted"] = results;
  if (o.json)
    PrintJson(j);
  else
  {
    std::cout << "ran pipeline '" << p.Name() << "' (" << p.StageIds().size() << " stages)\n";
    for (auto it = results.begin(); it != results.end(); ++it)
      std::cout << it.key() << ": bits " << it.value()["bits"].get<std::string>() << " payload "
                << it.value()["payload"].get<std::string>() << "\n";
  }
  return kExitOk;
}

class RunCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("run", "run a pipeline described in JSON");
    Sub->add_option("pipeline", file, "pipeline description (JSON)")->required();
    Sub->add_option("--set", sets, "set a pipeline variable: NAME=VALUE (repeatable)");
    Sub->add_flag("--json", o.json, "print one JSON object on stdout");
    Sub->add_flag("-q,--quiet", o.quiet, "no progress output");
    Sub->add_option("--threads", o.threads, "worker threads (0 = all cores)");
    AddKey(Sub, o);
  }
  int Run() override { return CmdRun(o, file, sets); }
  bool ReadsMeshes() const override { return true; }

private:
  Common o;
  std::string file;
  std::vector<std::string> sets;
};
} // namespace

std::unique_ptr<Command> MakeRunCommand()
{
  return std::make_unique<RunCommand>();
}
} // namespace meshmark::cli
