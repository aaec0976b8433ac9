// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark's attacks by their command-line names: the protocol's units
// and levels, and the pipeline stage each maps to (`meshmark attack`, the
// bench and the ParaView time series read this one table).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace meshmark
{
struct AttackSpec
{
  const char* name;
  const char* stage;
  const char* levelParam; // nullptr: takes no level
  const char* unit;
  const char* levels; // the protocol's levels, space-separated ("-": none)
  const char* extra;  // a fixed parameter "k=v", or nullptr
};
const std::vector<AttackSpec>& AttackTable();
/// A protocol attack by name, or "average" (collusion: not in the table,
/// since it needs a second marked copy; the bench makes one).
const AttackSpec* FindAttack(const std::string& name);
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
