// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/histogram_mapping.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace meshmark
{
namespace
{
// S(k) and dS/dk from precomputed logs; zero values contribute nothing (k > 0).
void Evaluate(const std::vector<double>& logy,
  const std::vector<double>& wt,
  double wsum,
  double k,
  double& s,
  double& ds)
{
  double a = 0, b = 0;
  for (std::size_t i = 0; i < logy.size(); ++i)
  {
    const double e = wt[i] * std::exp(k * logy[i]);
    a += e;
    b += e * logy[i];
  }
  s = a / wsum;
  ds = b / wsum;
}
} // namespace

double MappedMoment(const double* y, const double* w, std::size_t n, double k)
{
  double a = 0, ws = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double wi = w ? w[i] : 1.0;
    ws += wi;
    if (y[i] > 0)
      a += wi * std::pow(y[i], k);
  }
  return ws > 0 ? a / ws : 0.0;
}

MappingSolution SolveMappingExponent(const double* y, const double* w, std::size_t n, double target)
{
  std::vector<double> logy, wt;
  logy.reserve(n);
  wt.reserve(n);
  double wsum = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double wi = w ? w[i] : 1.0;
    wsum += wi;
    if (y[i] > 0)
    {
      logy.push_back(std::log(std::min(y[i], 1.0)));
      wt.push_back(wi);
    }
  }
  MappingSolution sol;
  if (!(wsum > 0))
  {
    sol.reached = false;
    return sol;
  }
  double s, ds;
  Evaluate(logy, wt, wsum, 1.0, s, ds);
  if (std::fabs(s - target) < 1e-14)
  {
    sol.achieved = s;
    return sol;
  }
  // Bracket in k: S falls with k, so S(1) < target needs k < 1, else k > 1.
  double lo, hi;
  if (s < target)
  {
    lo = 1e-6;
    hi = 1.0;
  }
  else
  {
    lo = 1.0;
    hi = 1e6;
  }
  double slo, shi, d;
  Evaluate(logy, wt, wsum, lo, slo, d);
  Evaluate(logy, wt, wsum, hi, shi, d);
  if (slo < target || shi > target)
  {
    sol.reached = false;
    sol.k = slo < target ? lo : hi;
    sol.achieved = slo < target ? slo : shi;
    return sol;
  }
  double k = 1.0;
  for (int it = 0; it < 100; ++it)
  {
    Evaluate(logy, wt, wsum, k, s, ds);
    const double f = s - target;
    if (std::fabs(f) < 1e-12)
      break;
    if (f > 0)
      lo = k; // S too large: k must grow
    else
      hi = k;
    double next = (ds != 0) ? k - f / ds : 0.5 * (lo + hi);
    if (!(next > lo && next < hi))
      next = 0.5 * (lo + hi);
    if (hi - lo < 1e-15 * hi)
      break;
    k = next;
  }
  sol.k = k;
  sol.achieved = s;
  return sol;
}
double NormaliseInBin(HistogramStatistic s, double value, double lo, double hi)
{
  const double t = hi > lo ? std::clamp((value - lo) / (hi - lo), 0.0, 1.0) : 0.5;
  return s == HistogramStatistic::Mean ? t : 2.0 * t - 1.0;
}

double DenormaliseInBin(HistogramStatistic s, double x, double lo, double hi)
{
  const double t = s == HistogramStatistic::Mean ? x : 0.5 * (x + 1.0);
  return lo + t * (hi - lo);
}

double NeutralStatistic(HistogramStatistic s)
{
  return s == HistogramStatistic::Mean ? 0.5 : 1.0 / 3.0;
}

double StatisticScale(HistogramStatistic s, double alpha)
{
  return s == HistogramStatistic::Mean ? alpha : alpha / 3.0;
}

double SoftStatistic(HistogramStatistic s,
  const double* y,
  const double* w,
  std::size_t n,
  double alpha)
{
  if (n == 0)
    return 0.0;
  return (MappedMoment(y, w, n, 1.0) - NeutralStatistic(s)) / StatisticScale(s, alpha);
}

double MapNormalised(double x, double k)
{
  return (x < 0 ? -1.0 : 1.0) * std::pow(std::fabs(x), k);
}
} // namespace meshmark
