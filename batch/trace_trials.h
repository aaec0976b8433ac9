// SPDX-License-Identifier: GPL-3.0-or-later
// Validation of tracing (trace.h): the false-accusation bound measured.
//
// Each trial draws a mesh, a key and the codewords of L licensees, then a
// kind of suspect:
//   nobody    the mesh unmarked, or attacked unmarked (noise 0.3 %, 10
//             smoothing iterations, 9-bit quantization, QEM 50 %): every
//             accusation is false (the first null case);
//   guilty    a copy marked for one licensee, then a protocol attack drawn
//             at random (or none): the others are innocent (the second);
//   collusion two licensees' copies averaged vertex by vertex (average),
//             then an attack or none: the other L-2 are innocent.
// Each is read once and scored against all L codewords as `meshmark trace`
// does, standardized with the trial's reference readings (the mesh marked
// with the reference pattern and its complement under the trial's key); the trial records the
// false-accusation probability of the best licensee, and that of the best innocent. The report
// gives the measured rates of innocents below 1e-2 and 1e-3 against those bounds, and the
// accusation rates (right, wrong) per attack at the default threshold.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace meshmark
{
struct TraceTrialOptions
{
  std::string method;
  std::size_t trials = 3000;
  std::string mesh_dir;
  std::vector<std::string> meshes; ///< file names in mesh_dir (empty: every mesh there)
  std::size_t licensees = 50;
  std::size_t bits = 64;
  int jobs = 0; ///< 0: one per core
  std::uint64_t seed = 1;
  std::string out; ///< report folder
  bool quiet = false;
  /// Score the soft values with the blind threshold 0, not standardized
  /// with the owner's reference readings (trace.h) as `meshmark trace` does.
  bool blind_thresholds = false;
};

/// Runs the trials and writes out/{trials.csv, summary.json, report.md}.
/// Throws EvaluationError.
void RunTraceTrials(const TraceTrialOptions& o);
} // namespace meshmark
