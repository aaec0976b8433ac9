// SPDX-License-Identifier: GPL-3.0-or-later
#include "closest_points.h"

#include "vtkSMPTools.h"
#include "vtkType.h"

namespace meshmark
{
ClosestPoints::ClosestPoints(const TriMesh& target)
  : Bvh(target.view())
{
}

std::vector<ClosestHit> ClosestPoints::Query(const std::vector<double>& points) const
{
  const vtkIdType n = static_cast<vtkIdType>(points.size() / 3);
  std::vector<ClosestHit> hits(static_cast<std::size_t>(n));
  vtkSMPTools::For(0,
    n,
    [&](vtkIdType b, vtkIdType e)
    {
      for (vtkIdType i = b; i < e; ++i)
        hits[static_cast<std::size_t>(i)] = this->Bvh.Closest(&points[3 * i]);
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
