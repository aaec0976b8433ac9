// SPDX-License-Identifier: GPL-3.0-or-later
// Closest points on a triangle mesh's surface (VTK's static cell locator),
// for many query points at once, in parallel. Each query is independent, so
// the results do not depend on the thread count. Private to the module.
#pragma once

#include "vtkSmartPointer.h"

#include <array>
#include <vector>

class vtkPolyData;
class vtkStaticCellLocator;

namespace meshmark
{
class ClosestPoints
{
public:
  /// Builds the locator over `target` once.
  explicit ClosestPoints(vtkPolyData* target);
  ~ClosestPoints();

  struct Hit
  {
    double distance;
    long long cell;
    std::array<double, 3> point;
  };
  /// One hit per query point (xyz interleaved).
  std::vector<Hit> Query(const std::vector<double>& points) const;
  /// Distances only.
  std::vector<double> Distances(const std::vector<double>& points) const;

private:
  vtkSmartPointer<vtkStaticCellLocator> Locator;
};
} // namespace meshmark
