// SPDX-License-Identifier: GPL-3.0-or-later
#include "attack_protocol.h"

#include "evaluation_error.h"
#include "pipeline.h"

#include <sstream>

namespace meshmark
{
namespace
{
// The attacks of the stages with one input (collusion: false) or two, of
// the benchmark's protocol or the deployment ones.
std::vector<AttackSpec> AttacksOfStages(bool collusion, bool deployment)
{
  std::vector<AttackSpec> table;
  for (const StageDescription& d : StageDescriptions())
    if ((d.inputs.size() > 1) == collusion)
      for (const AttackSpec& a : d.attacks)
        if (a.deployment == deployment)
          table.push_back(a);
  return table;
}
} // namespace

const std::vector<AttackSpec>& AttackTable()
{
  static const std::vector<AttackSpec> table = AttacksOfStages(false, false);
  return table;
}

const std::vector<AttackSpec>& CollusionAttacks()
{
  static const std::vector<AttackSpec> table = AttacksOfStages(true, false);
  return table;
}

const std::vector<AttackSpec>& DeploymentAttacks()
{
  static const std::vector<AttackSpec> table = AttacksOfStages(false, true);
  return table;
}

const AttackSpec* FindAttack(const std::string& name)
{
  for (const auto* table : { &AttackTable(), &DeploymentAttacks(), &CollusionAttacks() })
    for (const auto& a : *table)
      if (name == a.name)
        return &a;
  return nullptr;
}

bool AttackTakesSecondCopy(const AttackSpec& a)
{
  return GetStageDescription(a.stage).inputs.size() > 1;
}

std::map<std::string, std::string> AttackParamsOrDefault(const AttackSpec& a,
  const std::string& level,
  std::uint64_t seed)
{
  if (level.empty() && AttackTakesSecondCopy(a))
  {
    // A collusion's level (the other copy's weight) defaults to the stage's.
    std::map<std::string, std::string> p;
    if (AttackTakesSeed(a))
      p["seed"] = std::to_string(seed);
    return p;
  }
  return AttackParams(a, level, seed);
}

bool AttackTakesSeed(const AttackSpec& a)
{
  return GetStageDescription(a.stage).FindParam("seed") != nullptr;
}

std::vector<std::string> ProtocolLevels(const AttackSpec& a)
{
  std::vector<std::string> levels;
  if (!a.levelParam)
    return { "" };
  std::istringstream ls(a.levels);
  for (std::string l; ls >> l;)
    levels.push_back(l);
  return levels;
}

std::map<std::string, std::string> AttackParams(const AttackSpec& a,
  const std::string& level,
  std::uint64_t seed)
{
  std::map<std::string, std::string> p;
  if (AttackTakesSeed(a))
    p["seed"] = std::to_string(seed);
  if (a.levelParam)
  {
    if (level.empty())
      throw EvaluationError(EvaluationError::Usage,
        std::string("attack '") + a.name + "' needs a level: " + a.name + ":LEVEL (" + a.unit +
          ")");
    p[a.levelParam] = level;
  }
  else if (!level.empty())
    throw EvaluationError(
      EvaluationError::Usage, std::string("attack '") + a.name + "' takes no level");
  if (a.extra)
  {
    const std::string e = a.extra;
    p[e.substr(0, e.find('='))] = e.substr(e.find('=') + 1);
  }
  return p;
}

} // namespace meshmark
