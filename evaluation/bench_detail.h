// SPDX-License-Identifier: GPL-3.0-or-later
// What the bench's report and plots share (not installed): the summary of a
// method x mesh x operating point, and the plots drawn from it.
#pragma once

#include "benchmark.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace meshmark::bench_detail
{
// Mean over trials, per method x mesh x operating point.
struct Summary
{
  std::vector<double> strength, mrms, hausdorff, msdm2;
  std::map<std::pair<std::string, std::string>, std::vector<double>> ber; // (attack, level)
  int errors = 0;
  // With ecc: attack levels read (not "none"), those whose payload came
  // back right, and those with a raw BER <= 0.05 but no payload.
  int read = 0, payload_ok = 0, missed_at_low_ber = 0;
};

/// The mean (NaN for none).
double Mean(const std::vector<double>& v);

/// The plots (gnuplot, when installed) under dir/plots: BER against each
/// attack's level per mesh, and distortion against strength; their names
/// relative to dir are added to plots.
void WritePlots(const BenchConfig& c,
  const std::map<std::string, Summary>& sum,
  const std::vector<nlohmann::json>& cells,
  const std::string& dir,
  bool quiet,
  nlohmann::json& plots);
} // namespace meshmark::bench_detail
