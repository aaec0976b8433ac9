// SPDX-License-Identifier: GPL-3.0-or-later
#include "level_series.h"

#include "description/param_description.h"

#include "mesh/array_names.h"

#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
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

std::vector<double> LevelTimes(const std::vector<double>& levels)
{
  bool increasing = true;
  for (std::size_t i = 1; i < levels.size(); ++i)
    increasing = increasing && levels[i] > levels[i - 1];
  if (increasing)
    return levels;
  std::vector<double> t(levels.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    t[i] = static_cast<double>(i);
  return t;
}

void AdvertiseLevelSteps(vtkInformation* out, const std::vector<double>& levels)
{
  if (levels.empty())
  {
    out->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    out->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
    return;
  }
  const std::vector<double> t = LevelTimes(levels);
  out->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), t.data(), static_cast<int>(t.size()));
  const double range[2] = { t.front(), t.back() };
  out->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
}

std::size_t RequestedLevel(vtkInformation* out, const std::vector<double>& levels)
{
  if (levels.empty() || !out->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
    return 0;
  const double t = out->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  if (!std::isfinite(t))
    return 0;
  const std::vector<double> times = LevelTimes(levels);
  std::size_t best = 0;
  for (std::size_t i = 1; i < times.size(); ++i)
    if (std::abs(times[i] - t) < std::abs(times[best] - t))
      best = i;
  return best;
}

void MarkLevel(vtkPolyData* output, const LevelSeries& s, std::size_t k, vtkIdType seed)
{
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), LevelTimes(s.levels)[k]);
  vtkNew<vtkDoubleArray> level;
  level->SetName(names::AttackLevel);
  level->InsertNextValue(s.levels[k]);
  output->GetFieldData()->AddArray(level);
  vtkNew<vtkIdTypeArray> seedArray;
  seedArray->SetName(names::AttackSeed);
  seedArray->InsertNextValue(seed);
  output->GetFieldData()->AddArray(seedArray);
}
} // namespace meshmark
