// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark's attacks by their command-line names: the protocol's units
// and levels, and the pipeline stage each maps to (`meshmark attack`, the
// bench and the ParaView time series read this one table, gathered from the
// stages' descriptions: StageDescription::attacks).
#pragma once

#include "pipeline.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace meshmark
{
/// The protocol attacks of one mesh, in the order the stages describe them
/// (filters/attacks/attacks_stages.cpp).
const std::vector<AttackSpec>& AttackTable();
/// The attacks of two copies of one model (collusion: "average"): not
/// protocol attacks of one mesh, so not in AttackTable; the bench makes the
/// second copy, `meshmark attack` takes it with --with.
const std::vector<AttackSpec>& CollusionAttacks();
/// The deployment attacks (what publishing a copy does to it: Draco
/// compression, meshoptimizer's simplifier): not the published protocol's,
/// so not in AttackTable either; `meshmark attack` and the bench take them
/// by name.
const std::vector<AttackSpec>& DeploymentAttacks();
/// An attack of any of the tables by name, or nullptr.
const AttackSpec* FindAttack(const std::string& name);
/// Whether the attack's stage takes a second copy (a second input).
bool AttackTakesSecondCopy(const AttackSpec& a);
/// AttackParams, but a collusion without a level takes its stage's default.
std::map<std::string, std::string> AttackParamsOrDefault(const AttackSpec& a,
  const std::string& level,
  std::uint64_t seed);
/// Whether the attack's stage takes a seed (its description has one).
bool AttackTakesSeed(const AttackSpec& a);
/// The protocol's levels of an attack ({""} for one that takes none).
std::vector<std::string> ProtocolLevels(const AttackSpec& a);
/// Stage parameters for one level of an attack (level "" for none).
/// Throws EvaluationError (Usage) for a missing or unexpected level.
std::map<std::string, std::string> AttackParams(const AttackSpec& a,
  const std::string& level,
  std::uint64_t seed);
} // namespace meshmark
