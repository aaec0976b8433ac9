// SPDX-License-Identifier: GPL-3.0-or-later
// The histogram mapping y -> y^k of Cho et al. (2007), shared by every
// histogram-statistic method (Cho, Luo & Bors).
//
// For values y in [0, 1] with weights w, S(k) = sum(w y^k) / sum(w) falls
// monotonically with k. Mean-type marks use y = normalised value in [0, 1];
// variance-type marks use y = x^2 for x in [-1, 1] (x -> sign(x)|x|^k maps
// x^2 to (x^2)^k), so both reduce to solving S(k) = target.
#pragma once

#include <cstddef>

namespace meshmark
{
struct MappingSolution
{
  double k = 1.0;        // exponent to apply
  double achieved = 0.0; // S(k)
  bool reached = true;   // false when the target lies outside S's range
};

/// Finds k with S(k) = target by safeguarded Newton iteration on a bracket.
/// y: n values in [0, 1]; w: n weights (nullptr = equal weights).
MappingSolution SolveMappingExponent(const double* y,
  const double* w,
  std::size_t n,
  double target);

/// S(k) for the given values.
double MappedMoment(const double* y, const double* w, std::size_t n, double k);
} // namespace meshmark
