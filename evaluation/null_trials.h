// SPDX-License-Identifier: GPL-3.0-or-later
// Validation of the detection p-value (filters/kernels/crypto/detection.h).
//
// Null trials: meshes that do not carry the mark tested for. Each fetched
// mesh gives a pool of suspects: the mesh itself, attacked unmarked copies
// (noise, smoothing, quantization, simplification), a copy marked by the
// method under another key, one marked under the same key with another
// payload, and one marked by another method. Each trial draws a suspect, a
// fresh key and a fresh payload from its trial number, extracts (the whole
// extraction, frame or pose search included) and records the p-value of
// the expected-payload test, and with `ecc` that of the error-correction
// test. Under the null model the first is uniform: the report gives a
// Kolmogorov-Smirnov test, the measured rates at 1e-2, 1e-3 and 1e-4 with
// the 95 % binomial interval of the nominal rate, a tail QQ plot.
//
// Positive trials: each mesh marked under a key, then every protocol
// attack, extracted with the payload: the detection rate at the default
// false alarm per attack, and the ROC against the null trials.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace meshmark
{
struct NullTrialOptions
{
  std::string method;
  std::size_t trials = 10000;
  std::string mesh_dir;
  std::vector<std::string> meshes;          ///< file names in mesh_dir (empty: every mesh there)
  std::vector<std::string> positive_meshes; ///< meshes for the positive trials (empty: none)
  std::size_t bits = 64;
  int jobs = 0; ///< 0: one per core
  std::uint64_t seed = 1;
  std::string out; ///< report folder
  bool quiet = false;
};

/// Runs the trials and writes out/{null.csv, positive.csv, summary.json,
/// report.md, qq.png, roc.png}. Throws EvaluationError.
void RunNullTrials(const NullTrialOptions& o);
} // namespace meshmark
