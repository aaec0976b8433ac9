// SPDX-License-Identifier: GPL-3.0-or-later
#include "geodesic_sync.h"

#include "mesh/vec3.h"

#include <cmath>
#include <utility>

namespace meshmark
{
namespace
{
// An orthonormal basis (u, v) of the plane of face f; false if degenerate.
bool TangentBasis(const TriMeshView& m, Index f, Vec3& u, Vec3& v)
{
  const Index* t = m.tri + 3 * f;
  const Vec3 a = At(m.xyz, t[0]), b = At(m.xyz, t[1]), c = At(m.xyz, t[2]);
  const Vec3 e = b - a;
  const Vec3 n = Cross(e, c - a);
  const double le = Norm(e), ln = Norm(n);
  if (!(le > 0 && ln > 0))
    return false;
  u = e * (1.0 / le);
  v = Cross(n * (1.0 / ln), u);
  return true;
}
} // namespace

RefinedReading RefineGeodesicSource(FastMarching& marching,
  const TriMeshView& mesh,
  const TriangleBvh& bvh,
  const SurfacePoint& start,
  GeodesicExtractResult first,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& options,
  const ReadingScore& score,
  const SourceSearchOptions& search)
{
  return RefineSource(
    mesh,
    bvh,
    start,
    std::move(first),
    [&](const SurfacePoint& s) { return GeodesicExtract(marching, mesh, s, assignment, options); },
    score,
    search);
}

RefinedReading RefineSource(const TriMeshView& mesh,
  const TriangleBvh& bvh,
  const SurfacePoint& start,
  GeodesicExtractResult first,
  const SourceReader& read,
  const ReadingScore& score,
  const SourceSearchOptions& search)
{
  RefinedReading best;
  best.source = start;
  best.score = score(first.soft);
  const double width = first.strip_width;
  best.reading = std::move(first);
  if (!(width > 0) || search.max_reads <= 0)
    return best;
  // The eight compass directions, in a fixed order.
  static const double kDir[8][2] = {
    { 1, 0 }, { 0, 1 }, { -1, 0 }, { 0, -1 }, { 1, 1 }, { -1, 1 }, { -1, -1 }, { 1, -1 }
  };
  double step = search.first_step * width;
  while (step >= search.last_step * width && best.reads < search.max_reads)
  {
    Vec3 u, v;
    if (!TangentBasis(mesh, best.source.face, u, v))
      break;
    const Vec3 p{ best.source.point[0], best.source.point[1], best.source.point[2] };
    int winner = -1;
    SurfacePoint winnerSource;
    GeodesicExtractResult winnerReading;
    double winnerScore =
      best.score + search.min_gain * static_cast<double>(best.reading.soft.size());
    for (int d = 0; d < 8 && best.reads < search.max_reads; ++d)
    {
      const double s = step / std::hypot(kDir[d][0], kDir[d][1]);
      const Vec3 q = p + u * (s * kDir[d][0]) + v * (s * kDir[d][1]);
      const ClosestHit h = bvh.Closest(q.data(), &best.source.face, 1);
      if (h.face < 0)
        continue;
      SurfacePoint candidate;
      candidate.face = h.face;
      candidate.point = h.point;
      GeodesicExtractResult r = read(candidate);
      ++best.reads;
      const double sc = score(r.soft);
      if (sc > winnerScore)
      {
        winner = d;
        winnerScore = sc;
        winnerSource = candidate;
        winnerReading = std::move(r);
      }
    }
    if (winner < 0)
    {
      step *= 0.5;
      continue;
    }
    best.source = winnerSource;
    best.reading = std::move(winnerReading);
    best.score = winnerScore;
    ++best.moves;
  }
  return best;
}
} // namespace meshmark
