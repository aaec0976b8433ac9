// SPDX-License-Identifier: GPL-3.0-or-later
// Attack levels as a time series: an attack given a list of levels (and of
// seeds) advertises one time step per level, so that ParaView's time
// controls scrub through them; the step a request asks for picks the level.
// The time values are the levels themselves when they increase (noise
// "0.05 0.10 0.30": times 0.05, 0.10, 0.30, so the time toolbar shows the
// amplitude), else the steps' indices 0 .. n-1; either way the output's
// field data names the level shown (AttackLevel, and AttackSeed).
#pragma once

#include "vtkType.h"

#include <string>
#include <vector>

class vtkInformation;
class vtkPolyData;

namespace meshmark
{
struct LevelSeries
{
  std::vector<double> levels;
  std::vector<vtkIdType> seeds; // empty, or one per level
};
/// "0.05 0.10 0.30" and "11 12 13"; throws std::invalid_argument.
LevelSeries ParseLevelSeries(const std::string& levels, const std::string& seeds);
/// The time values of the levels: the levels if they strictly increase,
/// else 0 .. n-1.
std::vector<double> LevelTimes(const std::vector<double>& levels);
/// On the output information: the levels' time values (none when there
/// are no levels).
void AdvertiseLevelSteps(vtkInformation* out, const std::vector<double>& levels);
/// The level a request asks for: the index of the time value nearest its
/// update time (0 without one).
std::size_t RequestedLevel(vtkInformation* out, const std::vector<double>& levels);
/// Marks an output as level k of the series: its data time and the field
/// arrays AttackLevel and AttackSeed.
void MarkLevel(vtkPolyData* output, const LevelSeries& s, std::size_t k, vtkIdType seed);
} // namespace meshmark
