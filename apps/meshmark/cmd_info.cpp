// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark info: a mesh's topology as read and after sanitizing.
#include "cmd_support.h"
#include "command.h"

#include "mesh/mesh_cleaning.h"

#include "vtkMeshSanitize.h"

#include <CLI/CLI.hpp>

#include <iostream>

namespace meshmark::cli
{
namespace
{
int CmdInfo(const Common& o, bool mergePoints)
{
  Setup(o);
  Pipeline p =
    Build("info", { { "input", o.input }, { "merge_points", mergePoints ? "true" : "false" } });
  auto* s = vtkMeshSanitize::SafeDownCast(p.Stage("sanitize"));
  s->ComputeReportsOn();
  RunPipeline(p, o);
  nlohmann::json j = ReportToJson(s->GetInputReport());
  j["file"] = o.input;
  j["as_read"] = ReportToJson(s->GetInputReport());
  j["sanitized"] = ReportToJson(s->GetOutputReport());
  j["version"] = MESHMARK_VERSION;
  if (o.json)
    PrintJson(j);
  else
  {
    auto line = [](const char* label, const MeshReport& r)
    {
      std::cout << label << r.vertices << " vertices, " << r.faces << " faces (" << r.non_triangles
                << " not triangles), " << r.components << " component(s), "
                << (r.closed ? "closed" : "open") << "; boundary edges " << r.boundary_edges
                << ", non-manifold edges " << r.nonmanifold_edges << ", duplicate faces "
                << r.duplicate_faces << ", degenerate faces " << r.degenerate_faces
                << ", unreferenced vertices " << r.unreferenced_vertices << ", coincident vertices "
                << r.coincident_vertices << "\n";
    };
    std::cout << o.input << "\n";
    line("  as read:   ", s->GetInputReport());
    line("  sanitized: ", s->GetOutputReport());
  }
  return kExitOk;
}

class InfoCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("info", "report a mesh's topology as read and after sanitizing");
    AddCommon(Sub, o, false);
    Sub->add_flag("--merge-points", mergePoints, "merge coincident vertices when sanitizing");
  }
  int Run() override { return CmdInfo(o, mergePoints); }
  bool ReadsMeshes() const override { return true; }

private:
  Common o;
  bool mergePoints = false;
};
} // namespace

std::unique_ptr<Command> MakeInfoCommand()
{
  return std::make_unique<InfoCommand>();
}
} // namespace meshmark::cli
