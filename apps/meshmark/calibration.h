// SPDX-License-Identifier: GPL-3.0-or-later
// Calibration of a method's strength to a distortion budget (the
// benchmark's operating points), shared by `embed --target-*` and `bench`.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace meshmark
{
/// A method's default strength (where calibration starts): cho-mean 0.02,
/// cho-var and geodesic-mean 0.1, geodesic-var 0.2, normal-bins 0.3.
double DefaultStrength(const std::string& method);
/// The largest strength a method takes: 0.49 for the Cho methods and
/// ProMean (a statistic of 1/2 +- alpha), 0.98 for ProVar (1/3 +- alpha/3),
/// 1 for normal-bins (Delta_max).
double MaxStrength(const std::string& method);
/// The top of the calibration search: 0.45, 0.9 for ProVar, 1 for
/// normal-bins.
double CalibrationCeiling(const std::string& method);

struct Calibration
{
  double strength = 0; // the largest strength found whose distortion <= target
  double distortion = 0;
  std::vector<std::pair<double, double>> evaluations; // (strength, distortion)
};

/// Search on log(strength): proportional steps (distortion grows roughly in
/// proportion to the strength) kept inside the bracket found so far; stops
/// when a strength lands in [0.97 target, target] or after max_evaluations.
/// Throws std::runtime_error when even the weakest strength exceeds target.
Calibration CalibrateStrength(const std::function<double(double)>& distortion_at,
  double target,
  double start,
  double min_strength,
  double max_strength,
  int max_evaluations = 12,
  const std::function<void(double, double)>& report = nullptr);

/// Past what a method can carry, more strength leaves more bits unreached
/// (its own blind check after embedding says so) and reads worse. From the
/// calibrated strength, step down by `factor` until a strength leaves none
/// (at most max_steps); returns the strongest of those tried that leaves the
/// fewest, and its unreached bits. A lower strength stays within the
/// distortion budget.
std::pair<double, int> ReduceWhileUnreached(const std::function<int(double)>& unreached_at,
  double strength,
  double factor = 0.75,
  int max_steps = 6);
} // namespace meshmark
