// SPDX-License-Identifier: GPL-3.0-or-later
// Calibration of a method's strength to a distortion budget (the
// benchmark's operating points), written once for `embed --target-mrms`,
// the bench and any other front end. The strength's range comes from the
// method's description (method_description.h).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

class vtkMeshMarkEmbedFilter;
class vtkPolyData;

namespace meshmark
{
class Pipeline;
struct Calibration
{
  double strength = 0; // the largest strength found whose distortion <= target
  double distortion = 0;
  std::vector<std::pair<double, double>> evaluations; // (strength, distortion)
  /// When stepping down for unreached bits moved it: the strength the
  /// distortion search found (else 0).
  double calibrated_strength = 0;
  int unreached_bits = 0; // at the strength kept
  double ceiling = 0;     // the method's calibration ceiling (CalibrateEmbedding)
};

/// An operating point: a distortion metric ("mrms": MRMS in % of the
/// diagonal, Metro-style; "msdm2") and its budget.
struct OperatingPoint
{
  std::string name;   // geometric | perceptual | ...
  std::string metric; // mrms | msdm2
  double target = 0;
};
/// The benchmark protocol's two operating points.
std::vector<OperatingPoint> ProtocolOperatingPoints();

/// The distortion of `distorted` against `reference` by `metric` ("mrms"
/// with `samples` area samples per surface, or "msdm2").
double MeasureDistortion(const std::string& metric,
  vtkPolyData* reference,
  vtkPolyData* distorted,
  int samples);

/// Calibrates an embedding stage (input connected, every other parameter
/// set) to an operating point: the distortion search from the method's
/// default strength up to its calibration ceiling, then, past what the
/// method can carry, the step-down while bits stay unreached. The stage is
/// left set to the strength found (not updated). `after_update` runs after
/// every update of the stage and throws when it failed; `report(line)`
/// gets one line per step (may be null). Throws std::runtime_error when no
/// strength reaches the budget.
Calibration CalibrateEmbedding(vtkMeshMarkEmbedFilter* embed,
  vtkPolyData* reference,
  const OperatingPoint& point,
  int samples,
  const std::function<void()>& after_update,
  const std::function<void(const std::string&)>& report = nullptr);

/// The same for a built embed pipeline (the shipped "embed": stages
/// "sanitize" and "embed") to an MRMS budget in %, with 200,000 samples:
/// what `meshmark embed --target-mrms` and a batch job's "target_mrms" run.
/// The pipeline's messages from the trial runs are cleared. Throws
/// RunError from a failed stage, std::runtime_error when no strength fits.
Calibration CalibratePipelineToMrms(Pipeline& pipeline,
  double target_percent,
  const std::function<void(const std::string&)>& report = nullptr);

/// The search's band: a strength is kept once its distortion is in
/// [kCalibrationBand x target, target].
inline constexpr double kCalibrationBand = 0.97;

/// Empty when the calibration reached its band; else why the copies fall
/// short of the target, for a person ("MRMS 0.0081 % reached, below the
/// target 0.02 %: the strength stopped at the calibration ceiling 0.9").
/// `unit`: the distortion's unit as printed (" %" for MRMS).
std::string CalibrationShortfall(const Calibration& c,
  double target,
  const std::string& metric = "MRMS",
  const std::string& unit = " %");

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
