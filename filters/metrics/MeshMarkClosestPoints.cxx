// SPDX-License-Identifier: GPL-3.0-or-later
#include "MeshMarkClosestPoints.h"

#include "vtkGenericCell.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkStaticCellLocator.h"

#include <cmath>
#include <mutex>

namespace meshmark
{
ClosestPoints::ClosestPoints(vtkPolyData* target)
  : Locator(vtkSmartPointer<vtkStaticCellLocator>::New())
{
  this->Locator->SetDataSet(target);
  // Built on one thread: the parallel build orders the cells of a bucket
  // differently from run to run, and the order decides which of two
  // equally close triangles a query returns (a last-bit difference in
  // MSDM2's matching). Queries stay parallel; each is independent.
  // LocalScope changes a process-wide setting, so concurrent builds (the
  // bench's parallel jobs) are serialised to keep every build sequential.
  static std::mutex buildMutex;
  std::lock_guard<std::mutex> lock(buildMutex);
  vtkSMPTools::Config sequential;
  sequential.MaxNumberOfThreads = 1;
  vtkSMPTools::LocalScope(sequential, [&] { this->Locator->BuildLocator(); });
}

ClosestPoints::~ClosestPoints() = default;

std::vector<ClosestPoints::Hit> ClosestPoints::Query(const std::vector<double>& points) const
{
  const vtkIdType n = static_cast<vtkIdType>(points.size() / 3);
  std::vector<Hit> hits(static_cast<std::size_t>(n));
  vtkSMPThreadLocalObject<vtkGenericCell> cells;
  vtkSMPTools::For(0,
    n,
    [&](vtkIdType b, vtkIdType e)
    {
      vtkGenericCell* cell = cells.Local();
      for (vtkIdType i = b; i < e; ++i)
      {
        double x[3] = { points[3 * i], points[3 * i + 1], points[3 * i + 2] };
        Hit& h = hits[static_cast<std::size_t>(i)];
        double dist2;
        vtkIdType cellId;
        int subId;
        this->Locator->FindClosestPoint(x, h.point.data(), cell, cellId, subId, dist2);
        h.distance = std::sqrt(dist2);
        h.cell = cellId;
      }
    });
  return hits;
}

std::vector<double> ClosestPoints::Distances(const std::vector<double>& points) const
{
  const auto hits = this->Query(points);
  std::vector<double> d(hits.size());
  for (std::size_t i = 0; i < hits.size(); ++i)
    d[i] = hits[i].distance;
  return d;
}
} // namespace meshmark
