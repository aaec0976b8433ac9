// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration.h"

#include "description/method_description.h"
#include "description/param_description.h"
#include "pipeline.h"
#include "vtkAlgorithm.h"
#include "vtkMSDM2.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSurfaceDistance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
      if (d >= kCalibrationBand * target || a >= max_strength)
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

std::vector<OperatingPoint> ProtocolOperatingPoints()
{
  return { { "geometric", "mrms", 0.02 }, { "perceptual", "msdm2", 0.20 } };
}

double MeasureDistortion(const std::string& metric,
  vtkPolyData* reference,
  vtkPolyData* distorted,
  int samples)
{
  if (metric == "msdm2")
  {
    vtkNew<vtkMSDM2> m;
    m->SetReferenceData(reference);
    m->SetDistortedData(distorted);
    m->Update();
    return m->GetMSDM2();
  }
  if (metric != "mrms")
    throw std::invalid_argument("unknown distortion metric '" + metric + "' (mrms or msdm2)");
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(reference);
  d->SetDistortedData(distorted);
  d->SetNumberOfSamples(samples);
  d->Update();
  return d->GetMRMS();
}

Calibration CalibrateEmbedding(vtkMeshMarkEmbedFilter* embed,
  vtkPolyData* reference,
  const OperatingPoint& point,
  int samples,
  const std::function<void()>& after_update,
  const std::function<void(const std::string&)>& report)
{
  const MethodDescription& method = GetMethod(embed->GetMethodName());
  const char* unit = point.metric == "mrms" ? " %" : "";
  auto update = [&](double a)
  {
    embed->SetStrength(a);
    embed->Update();
    after_update();
  };
  auto measure = [&](double a)
  {
    update(a);
    return MeasureDistortion(
      point.metric, reference, vtkPolyData::SafeDownCast(embed->GetOutputDataObject(0)), samples);
  };
  Calibration c = CalibrateStrength(measure,
    point.target,
    method.default_strength,
    kMinCalibrationStrength,
    method.calibration_ceiling,
    12,
    [&](double a, double d)
    {
      if (report)
        report("strength " + NumberText(a) + " -> " + point.metric + " " + NumberText(d) + unit);
    });
  const auto reduced = ReduceWhileUnreached(
    [&](double a)
    {
      update(a);
      const int u = embed->GetUnreachedBits();
      if (report && a != c.strength)
        report("strength " + NumberText(a) + " leaves " + std::to_string(u) + " bits unreached");
      return u;
    },
    c.strength);
  c.ceiling = method.calibration_ceiling;
  c.unreached_bits = reduced.second;
  if (reduced.first != c.strength)
  {
    c.calibrated_strength = c.strength;
    c.strength = reduced.first;
    c.distortion = measure(c.strength);
  }
  embed->SetStrength(c.strength);
  return c;
}
Calibration CalibratePipelineToMrms(Pipeline& p,
  double target,
  const std::function<void(const std::string&)>& report)
{
  auto* embed = vtkMeshMarkEmbedFilter::SafeDownCast(p.Stage("embed"));
  vtkAlgorithm* clean = p.Stage("sanitize");
  if (!embed || !clean)
    throw std::runtime_error("calibration needs an embed pipeline (stages sanitize and embed)");
  clean->Update();
  Calibration c = CalibrateEmbedding(
    embed,
    vtkPolyData::SafeDownCast(clean->GetOutputDataObject(0)),
    { "target", "mrms", target },
    200000,
    [&]
    {
      auto* marked = vtkPolyData::SafeDownCast(embed->GetOutputDataObject(0));
      if (!marked || marked->GetNumberOfPoints() == 0)
        p.Run(false); // throws the stage's error
    },
    report);
  // The trial runs' warnings (strips unreached at strengths not kept)
  // would mislead: the final run reports its own.
  p.ClearMessages();
  embed->Modified();
  return c;
}

std::string CalibrationShortfall(const Calibration& c,
  double target,
  const std::string& metric,
  const std::string& unit)
{
  if (!(c.distortion < kCalibrationBand * target))
    return "";
  auto g3 = [](double v)
  {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return std::string(b);
  };
  std::string why;
  if (c.calibrated_strength > 0)
    why = "the strength was lowered from " + g3(c.calibrated_strength) + " to " + g3(c.strength) +
          " so that every bit is reached";
  else if (c.ceiling > 0 && c.strength >= c.ceiling)
    why = "the strength stopped at the method's calibration ceiling " + g3(c.ceiling);
  else
    why = "the search stopped at strength " + g3(c.strength) + " after " +
          std::to_string(c.evaluations.size()) + " evaluations";
  return metric + " " + g3(c.distortion) + unit + " reached, below the target " + g3(target) +
         unit + ": " + why;
}
} // namespace meshmark
