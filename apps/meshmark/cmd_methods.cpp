// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark methods: list the methods, from their descriptions.
#include "cmd_support.h"
#include "command.h"

#include <CLI/CLI.hpp>

#include <iostream>

namespace meshmark::cli
{
namespace
{
int CmdMethods(bool json)
{
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : Methods())
  {
    auto params = [&](ParamUse use)
    {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& p : d.StageParams(use))
        a.push_back(ParamJson(p));
      return a;
    };
    list.push_back({ { "name", d.name },
      { "title", d.title },
      { "reference", d.reference },
      { "blind", d.blind },
      { "needs_record", !d.blind },
      { "strength",
        { { "meaning", d.strength_meaning },
          { "default", d.default_strength },
          { "max", d.max_strength },
          { "calibration_ceiling", d.calibration_ceiling } } },
      { "embed_stage", d.EmbedStage() },
      { "extract_stage", d.ExtractStage() },
      { "embed_class", d.embed_class },
      { "extract_class", d.extract_class },
      { "embed_parameters", params(ParamUse::Embed) },
      { "extract_parameters", params(ParamUse::Extract) } });
  }
  if (json)
    PrintJson({ { "methods", list }, { "version", MESHMARK_VERSION } });
  else
    for (const auto& d : Methods())
    {
      std::cout << d.name << (d.blind ? " (blind)" : " (private: needs the owner's record)")
                << "\n  " << d.title << "\n  strength: " << d.strength_meaning << "; default "
                << NumberText(d.default_strength) << ", at most " << NumberText(d.max_strength)
                << ", calibrated up to " << NumberText(d.calibration_ceiling) << "\n";
      for (const auto& p : d.params)
        std::cout << "  " << p.param.Flag()
                  << (p.use == ParamUse::Embed      ? " (embed)"
                       : p.use == ParamUse::Extract ? " (extract)"
                                                    : "")
                  << ": " << p.param.help << DefaultText(p.param) << "\n";
    }
  return kExitOk;
}

class MethodsCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand(
      "methods", "list the methods: strength, parameters (type, default, domain), stages");
    Sub->add_flag("--json", json, "print one JSON object on stdout");
  }
  int Run() override { return CmdMethods(json); }

private:
  bool json = false;
};
} // namespace

std::unique_ptr<Command> MakeMethodsCommand()
{
  return std::make_unique<MethodsCommand>();
}
} // namespace meshmark::cli
