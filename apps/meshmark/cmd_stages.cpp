// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark stages: list the pipeline stages, or the ParaView plugin's XML.
#include "cmd_support.h"
#include "command.h"

#include "paraview_xml.h"

#include <CLI/CLI.hpp>

#include <iostream>

namespace meshmark::cli
{
namespace
{
int CmdStages(bool json, bool xml)
{
  if (xml)
  {
    std::cout << ParaViewServerManagerXml();
    return kExitOk;
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& s : StageDescriptions())
  {
    nlohmann::json params = nlohmann::json::array(), in = nlohmann::json::array(),
                   out = nlohmann::json::array(), fixed = nlohmann::json::object();
    for (const auto& p : s.params)
      params.push_back(ParamJson(p));
    for (const auto& port : s.inputs)
      in.push_back({ { "name", port.name }, { "help", port.help }, { "optional", port.optional } });
    for (const auto& port : s.outputs)
      out.push_back({ { "name", port.name }, { "help", port.help } });
    for (const auto& f : s.fixed)
      fixed[f.first] = f.second;
    nlohmann::json j = { { "type", s.type },
      { "vtk_class", s.vtk_class },
      { "label", s.label },
      { "help", s.help },
      { "inputs", in },
      { "outputs", out },
      { "params", params },
      { "fixed", fixed } };
    if (!s.method.empty())
      j["method"] = s.method;
    list.push_back(j);
  }
  if (json)
    PrintJson({ { "stages", list }, { "version", MESHMARK_VERSION } });
  else
    for (const auto& s : StageDescriptions())
    {
      std::cout << s.type << " (" << s.vtk_class << ", " << s.inputs.size() << " in, "
                << s.outputs.size() << " out): " << s.help << "\n";
      for (const auto& p : s.params)
        std::cout << "  " << p.name << " [" << ParamTypeName(p.type) << "]"
                  << (p.required ? " required" : "") << ": " << p.help << DefaultText(p) << "\n";
    }
  return kExitOk;
}

class StagesCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand(
      "stages", "list the pipeline stages: VTK class, ports, parameters (for meshmark run)");
    Sub->add_flag("--json", json, "print one JSON object on stdout");
    Sub->add_flag("--paraview-xml",
      xml,
      "print the ParaView plugin's server-manager XML (one proxy per stage)");
  }
  int Run() override { return CmdStages(json, xml); }

private:
  bool json = false, xml = false;
};
} // namespace

std::unique_ptr<Command> MakeStagesCommand()
{
  return std::make_unique<StagesCommand>();
}
} // namespace meshmark::cli
