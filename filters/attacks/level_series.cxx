// SPDX-License-Identifier: GPL-3.0-or-later
#include "level_series.h"

#include "description/param_description.h"

#include "vtkInformation.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace meshmark
{
LevelSeries ParseLevelSeries(const std::string& levels, const std::string& seeds)
{
  LevelSeries s;
  std::istringstream l(levels), k(seeds);
  for (std::string w; l >> w;)
    s.levels.push_back(ParseNumber(w));
  for (std::string w; k >> w;)
  {
    const long long v = ParseInteger(w);
    if (v < 0)
      throw std::invalid_argument("a seed is a non-negative integer, not " + w);
    s.seeds.push_back(static_cast<vtkIdType>(v));
  }
  if (!s.seeds.empty() && s.seeds.size() != s.levels.size())
    throw std::invalid_argument("the seed series needs one seed per level (" +
                                std::to_string(s.levels.size()) + "), it has " +
                                std::to_string(s.seeds.size()));
  return s;
}

void AdvertiseLevelSteps(vtkInformation* out, std::size_t n)
{
  if (n == 0)
  {
    out->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    out->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    return;
  }
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i)
    t[i] = static_cast<double>(i);
  out->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), t.data(), static_cast<int>(n));
  const double range[2] = { 0, static_cast<double>(n - 1) };
  out->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
}

std::size_t RequestedLevel(vtkInformation* out, std::size_t n)
{
  if (n == 0 || !out->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
    return 0;
  const double t = out->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  if (!std::isfinite(t) || t <= 0)
    return 0;
  return std::min(n - 1, static_cast<std::size_t>(std::llround(t)));
}
} // namespace meshmark
