// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark render: a PNG picture of a mark (render.cpp draws it).
#include "cmd_support.h"
#include "command.h"

#include "render.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>
#include <vector>

namespace meshmark::cli
{
namespace
{
class RenderCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("render",
      "write a PNG picture of a mark: the displacement from the original, strips or bins, or the "
      "soft values of an extraction (offscreen; under xvfb-run when there is no X display)");
    Sub->add_option("-i,--input", render.input, "the mesh (a marked copy, an --inspect file)");
    Sub->add_option("--reference",
      render.reference,
      "colour by the displacement from this original (per vertex when the vertices correspond, "
      "else the distance to its surface)");
    Sub->add_option("--array",
      render.array,
      "colour by this point or cell array (ids such as StripId or BinId on categorical colours); "
      "default: DisplacementMagnitude, StripId, BinId or GeodesicDistance, the first there");
    Sub->add_option("--extract-json",
      render.extract_json,
      "a bar chart of the soft value of every bit, from the output of extract --json");
    Sub->add_option("-o,--output", render.output, "the picture (.png)")->required();
    Sub->add_option("--size", size, "width x height in pixels (default 1024x768)");
    Sub->add_option("--title", render.title, "the title (default: what is shown)");
    Sub->add_flag("-q,--quiet", render.quiet, "no progress output");
  }

  int Run() override
  {
    if (std::sscanf(size.c_str(), "%dx%d", &render.width, &render.height) != 2)
      throw CliError(kExitUsage, "--size takes WIDTHxHEIGHT, e.g. 1024x768");
    // VTK's OpenGL window needs an X server: without a display, run again
    // under a virtual one.
    if (!std::getenv("DISPLAY") && !std::getenv("MESHMARK_UNDER_XVFB"))
    {
      setenv("MESHMARK_UNDER_XVFB", "1", 1);
      // -a finds a free display from -n on; starting from one of our own
      // makes two renders started at once unlikely to race for the same.
      std::vector<std::string> args = { "xvfb-run",
        "-a",
        "-n",
        std::to_string(100 + getpid() % 20000),
        "-s",
        "-screen 0 1280x1024x24" };
      char self[4096];
      const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
      self[len > 0 ? len : 0] = '\0';
      const std::vector<std::string>& line = CommandLine();
      for (std::size_t i = 0; i < line.size(); ++i)
        args.push_back(i == 0 && len > 0 ? std::string(self) : line[i]);
      std::vector<char*> cargs;
      for (auto& a : args)
        cargs.push_back(a.data());
      cargs.push_back(nullptr);
      execvp("xvfb-run", cargs.data());
      throw CliError(kExitFailure,
        "render needs an X display: none is set and xvfb-run is missing (apt-get install xvfb "
        "xauth)");
    }
    return RenderPicture(render);
  }
  bool ReadsMeshes() const override { return true; }

private:
  RenderOptions render;
  std::string size = "1024x768";
};
} // namespace

std::unique_ptr<Command> MakeRenderCommand()
{
  return std::make_unique<RenderCommand>();
}
} // namespace meshmark::cli
