// SPDX-License-Identifier: GPL-3.0-or-later
// The detection decision: is our mark, under our key, in this mesh? A
// p-value is the probability that a mesh without our mark (unmarked, or
// marked under another key) agrees at least this well; `detected` is
// p_value <= false_alarm.
//
// Null model. Every method XORs its N raw bits with a key-derived
// whitening stream. Read from a mesh that does not carry our mark, the
// de-whitened bits are then independent fair coins whatever the mesh's own
// bias, so:
//
// - with the expected payload ("expected-payload" test), the number K of
//   raw bits that agree with its embedding is Binomial(N, 1/2), and
//   p = P[K > k] + U P[K = k], with U uniform in [0, 1) from a keyed hash
//   of the bits read and of the expected codeword (a randomised p-value:
//   exactly uniform under the null, not only bounded by it, also for one
//   copy tested against many claimed payloads; the same on every run);
// - without it, with error correction ("error-correction" test), a mark is
//   a codeword whose CRC-16 checks: of the 2^N words only 2^P (P payload
//   bits) are ours. If the decoded payload's CRC checks and its codeword
//   lies d bits from the bits read, p = min(1, 2^P P[Bin(N, 1/2) <= d])
//   (a union bound over our codewords: conservative, below the nominal
//   rate); if the CRC fails, p = 1;
// - without either ("none"), every bit string is a valid payload and no
//   test can tell a mark from chance: p = 1.
//
// The frame and pose searches of the geodesic and normal-bin extractions
// choose by the soft values' magnitudes or by geometry, never by the signs
// the test counts; under the null those signs stay fair coins, so the
// search needs no correction (the null trials of experiments/null-trials check
// it, hypotheses included).
#pragma once

#include "crypto/payload_codec.h"

#include <limits>
#include <string>
#include <vector>

namespace meshmark
{
constexpr double kDefaultFalseAlarm = 1e-6;

struct Detection
{
  std::string test = "none"; ///< "expected-payload", "error-correction" or "none"
  double p_value = 1;
  std::size_t bits = 0;  ///< N, the raw bits tested
  std::size_t agree = 0; ///< raw bits agreeing with the expected / decoded codeword
  double false_alarm = kDefaultFalseAlarm;
  bool detected = false;
};

/// The N raw bits an expected payload (hex) is embedded as, before
/// whitening: the payload itself, or with ecc its CRC and convolutional
/// encoding. Throws std::invalid_argument for a malformed payload.
Bits ExpectedRawBits(const std::string& expected_hex, std::size_t n, bool ecc);

/// A soft-weighted agreement test, conditional on the soft values read.
/// Under the null (a mesh without this codeword's mark) the de-whitened
/// signs are fair coins independent of their magnitudes w_i = |soft_i|,
/// so T = sum_i e_i w_i (e_i = +1 where the sign agrees with the expected
/// bit, -1 where not) is a weighted Rademacher sum whose exact tail, given
/// the w_i, is the p-value. The weights are rounded to 512 levels of the
/// largest and the rounding's total error is subtracted from the observed
/// T, so the p-value is never below the exact one. Reliable bits count
/// more: after an averaging collusion the bits where the two codewords
/// differ read near 0 and no longer dilute the ones they share. With equal
/// weights it is the binomial test. Built once per extraction (the tail
/// table depends only on the magnitudes), then asked for many codewords.
class SoftAgreementTest
{
public:
  /// Weights w_i = min(|soft_i|, cap) (any function of the magnitudes
  /// keeps the null). Throws std::invalid_argument for cap <= 0.
  explicit SoftAgreementTest(const std::vector<double>& soft,
    double cap = std::numeric_limits<double>::infinity());
  /// P[T >= t_observed] for these expected raw bits (size N).
  double PValue(const Bits& expected) const;
  /// The observed T for these bits (in units of the soft values).
  double Score(const Bits& expected) const;

private:
  std::vector<double> Soft;
  std::vector<double> Weight; // |soft|, non-finite as 0
  std::vector<long> Level;    // rounded weights
  double Unit = 0;            // the value of one level
  double RoundingError = 0;   // sum |w_i - level_i * unit|
  std::vector<double> Tail;   // Tail[v + offset] = P[T_q >= v]
  long Offset = 0;
};

/// log P[K >= k] for K ~ Binomial(n, 1/2) (k <= n), accurate far in the tail.
double LogBinomialUpperTail(std::size_t n, std::size_t k);

/// The decision for an extraction. `expected_hex` may be empty (no
/// --expect); ecc says whether the payload carries error correction.
/// Throws std::invalid_argument for a malformed expected payload or a
/// false-alarm probability outside (0, 1).
Detection Detect(const std::string& key,
  const ExtractedPayload& got,
  const std::string& expected_hex,
  bool ecc,
  double false_alarm);
} // namespace meshmark
