// SPDX-License-Identifier: GPL-3.0-or-later
// Attack levels as a time series: an attack given a list of levels (and of
// seeds) advertises one time step per level, so that ParaView's time
// controls scrub through them; the step a request asks for picks the level.
#pragma once

#include "vtkType.h"

#include <string>
#include <vector>

class vtkInformation;

namespace meshmark
{
struct LevelSeries
{
  std::vector<double> levels;
  std::vector<vtkIdType> seeds; // empty, or one per level
};
/// "0.05 0.10 0.30" and "11 12 13"; throws std::invalid_argument.
LevelSeries ParseLevelSeries(const std::string& levels, const std::string& seeds);
/// On the output information: time steps 0 .. n-1 (none when n is 0).
void AdvertiseLevelSteps(vtkInformation* out, std::size_t n);
/// The level index a request asks for (its time step, rounded, clamped).
std::size_t RequestedLevel(vtkInformation* out, std::size_t n);
} // namespace meshmark
