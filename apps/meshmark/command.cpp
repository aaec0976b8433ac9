// SPDX-License-Identifier: GPL-3.0-or-later
#include "command.h"

#include <CLI/CLI.hpp>

namespace meshmark::cli
{
namespace
{
std::vector<std::string>& Line()
{
  static std::vector<std::string> line;
  return line;
}
} // namespace

void SetCommandLine(int argc, char** argv)
{
  Line().assign(argv, argv + argc);
}

const std::vector<std::string>& CommandLine()
{
  return Line();
}

bool Command::Chosen() const
{
  return Sub && static_cast<bool>(*Sub);
}

std::vector<std::unique_ptr<Command>> AllCommands()
{
  std::vector<std::unique_ptr<Command>> c;
  c.push_back(MakeEmbedCommand());
  c.push_back(MakeExtractCommand());
  c.push_back(MakeMethodsCommand());
  c.push_back(MakeStagesCommand());
  c.push_back(MakeInfoCommand());
  c.push_back(MakeRunCommand());
  c.push_back(MakeAttackCommand());
  c.push_back(MakeCompareCommand());
  c.push_back(MakeRenderCommand());
  c.push_back(MakeNullTrialsCommand());
  c.push_back(MakeBatchCommand());
  c.push_back(MakeTraceCommand());
  c.push_back(MakeTraceTrialsCommand());
  c.push_back(MakeRegistryCommand());
  c.push_back(MakeCodesCommand());
  c.push_back(MakeBenchCommand());
  return c;
}
} // namespace meshmark::cli
