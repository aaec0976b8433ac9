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

/// The statistic a bin (or strip) carries its bit in.
enum class HistogramStatistic
{
  Mean,    // values normalised to [0, 1], mean vs 1/2 (Cho method I, ProMean)
  Variance // values normalised to [-1, 1], second moment vs 1/3 (method II, ProVar)
};

/// Normalised value of `value` inside the bin [lo, hi] (clamped).
double NormaliseInBin(HistogramStatistic s, double value, double lo, double hi);
/// Inverse of NormaliseInBin.
double DenormaliseInBin(HistogramStatistic s, double x, double lo, double hi);
/// The statistic's value for "no mark" (1/2 or 1/3).
double NeutralStatistic(HistogramStatistic s);
/// The shift of the statistic that strength alpha asks for (one soft unit).
double StatisticScale(HistogramStatistic s, double alpha);
/// The mapping value y of a normalised x (x, or x^2 for the variance).
inline double MappingValue(HistogramStatistic s, double x)
{
  return s == HistogramStatistic::Mean ? x : x * x;
}
/// A bin's statistic in soft units: (S(1) - neutral) / scale, +-1 at the
/// strength alpha; y are its mapping values (0 for an empty bin).
double SoftStatistic(HistogramStatistic s,
  const double* y,
  const double* w,
  std::size_t n,
  double alpha);
/// x -> sign(x) |x|^k.
double MapNormalised(double x, double k);
} // namespace meshmark
