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
//   of the bits read (a randomised p-value: exactly uniform under the
//   null, not only bounded by it, and the same on every run);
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
// search needs no correction (the null trials of bench/null-trials check
// it, hypotheses included).
#pragma once

#include "payload_codec.h"

#include <string>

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
