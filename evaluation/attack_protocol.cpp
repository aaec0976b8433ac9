// SPDX-License-Identifier: GPL-3.0-or-later
#include "attack_protocol.h"

#include "evaluation_error.h"
#include "pipeline.h"

#include <sstream>

namespace meshmark
{
const std::vector<AttackSpec>& AttackTable()
{
  static const std::vector<AttackSpec> table = {
    { "noise",
      "noise",
      "amplitude",
      "% of the mean vertex-centroid distance (uniform)",
      "0.05 0.10 0.30 0.50",
      "distribution=uniform" },
    { "gnoise",
      "noise",
      "amplitude",
      "% of the mean vertex-centroid distance (Gaussian sigma)",
      "0.05 0.10 0.30 0.50",
      "distribution=gaussian" },
    { "smooth",
      "smooth",
      "iterations",
      "iterations of Laplacian smoothing, lambda 0.1",
      "5 10 30 50",
      nullptr },
    { "sinc",
      "sinc-smooth",
      "iterations",
      "iterations of windowed-sinc smoothing (extra)",
      "10 20 50",
      nullptr },
    { "quantize", "quantize", "bits", "bits per axis", "11 10 9 8 7", nullptr },
    { "simplify",
      "simplify",
      "percent",
      "% of the faces removed (QEM, VTK)",
      "10 30 50 70 90",
      "method=qem" },
    { "simplify-lt",
      "simplify",
      "percent",
      "% of the faces removed (Lindstrom-Turk, CGAL)",
      "10 30 50 70 90",
      "method=lindstrom-turk" },
    { "cluster",
      "cluster",
      "percent",
      "target % of the faces removed (grid vertex clustering)",
      "15 30 50",
      nullptr },
    { "subdivide",
      "subdivide",
      "scheme",
      "scheme: midpoint, loop or sqrt3",
      "midpoint sqrt3 loop",
      nullptr },
    { "remesh",
      "remesh",
      "edge_factor",
      "target edge length in mean edge lengths (CGAL isotropic)",
      "1 2",
      nullptr },
    { "crop",
      "crop",
      "percent",
      "% of the vertices removed by a random plane",
      "10 30 50",
      nullptr },
    { "similarity", "similarity", nullptr, "none (one random draw per seed)", "-", nullptr },
    { "reorder", "reorder", nullptr, "none (one random draw per seed)", "-", nullptr },
  };
  return table;
}

const std::vector<AttackSpec>& CollusionAttacks()
{
  static const std::vector<AttackSpec> table = {
    { "average", "average", "weight", "weight of a second licensee's copy", "0.5", nullptr },
  };
  return table;
}

const AttackSpec* FindAttack(const std::string& name)
{
  for (const auto* table : { &AttackTable(), &CollusionAttacks() })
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
