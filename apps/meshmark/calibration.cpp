// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace meshmark
{
Calibration CalibrateStrength(const std::function<double(double)>& distortion_at,
  double target,
  double start,
  double min_strength,
  double max_strength,
  int max_evaluations,
  const std::function<void(double, double)>& report)
{
  Calibration best;
  double lo = 0, hi = 0; // strengths known to be under / over the target
  double a = std::clamp(start, min_strength, max_strength);
  for (int it = 0; it < max_evaluations; ++it)
  {
    const double d = distortion_at(a);
    best.evaluations.emplace_back(a, d);
    if (report)
      report(a, d);
    if (d <= target)
    {
      if (a > best.strength)
      {
        best.strength = a;
        best.distortion = d;
      }
      lo = std::max(lo, a);
      if (d >= 0.97 * target || a >= max_strength)
        break;
    }
    else
    {
      hi = hi > 0 ? std::min(hi, a) : a;
      if (a <= min_strength)
        break;
    }
    double next = a * target / std::max(d, 1e-300) * 0.995;
    if (hi > 0 && next >= hi)
      next = lo > 0 ? std::sqrt(lo * hi) : 0.5 * hi;
    if (lo > 0 && next <= lo)
      next = hi > 0 ? std::sqrt(lo * hi) : 2 * lo;
    a = std::clamp(next, min_strength, max_strength);
  }
  if (best.strength == 0)
  {
    std::string tried;
    for (const auto& e : best.evaluations)
      tried +=
        (tried.empty() ? "" : ", ") + std::to_string(e.first) + " -> " + std::to_string(e.second);
    throw std::runtime_error("cannot reach a distortion of " + std::to_string(target) +
                             " (strength -> distortion: " + tried + ")");
  }
  return best;
}

double DefaultStrength(const std::string& method)
{
  if (method == "normal-bins")
    return 0.3;
  if (method == "geodesic-var")
    return 0.2;
  return method == "cho-mean" ? 0.02 : 0.1;
}

double MaxStrength(const std::string& method)
{
  if (method == "normal-bins")
    return 1.0;
  return method == "geodesic-var" ? 0.98 : 0.49;
}

double CalibrationCeiling(const std::string& method)
{
  if (method == "normal-bins")
    return 1.0;
  return method == "geodesic-var" ? 0.9 : 0.45;
}

std::pair<double, int> ReduceWhileUnreached(const std::function<int(double)>& unreached_at,
  double strength,
  double factor,
  int max_steps)
{
  // The count is noisy in the strength (a lower one may leave as many, the
  // next none): every step is tried until one leaves none, and the
  // strongest of those leaving the fewest is kept.
  int unreached = unreached_at(strength);
  double tried = strength;
  for (int step = 0; step < max_steps && unreached > 0; ++step)
  {
    tried *= factor;
    const int u = unreached_at(tried);
    if (u < unreached)
    {
      strength = tried;
      unreached = u;
    }
  }
  return { strength, unreached };
}
} // namespace meshmark
