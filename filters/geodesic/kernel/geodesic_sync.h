// SPDX-License-Identifier: GPL-3.0-or-later
// Synchronisation of the geodesic reading: the source found blind on an
// attacked copy (the key's line through the moment frame, its farthest
// crossing) lies near, not on, the source the mark was embedded from.
// With N strips over the distance range, a source off by a tenth of a
// strip width already mixes neighbouring strips (bunny00, 172 strips after
// QEM 50 % and noise 0.1 %: the found source read a BER of 0.22, points
// 0.1-0.15 % of the range away read every payload bit). The reading is
// therefore refined: a compass search of the source on the surface that
// maximises the strips' confidence (a function of the soft values'
// magnitudes only, so that under the null the signs stay fair coins).
#pragma once

#include "geodesic_watermark.h"
#include "geometry/fast_marching.h"
#include "geometry/triangle_bvh.h"
#include "mesh/mesh_types.h"

#include <functional>
#include <vector>

namespace meshmark
{
struct SourceSearchOptions
{
  int max_reads = 48;       // readings (marches) the search may add
  double first_step = 0.2;  // in strip widths of the first reading
  double last_step = 0.025; // the search stops below this step
  double min_gain = 0.02;   // a move must raise the score by more, per bit
};

struct RefinedReading
{
  SurfacePoint source;
  GeodesicExtractResult reading;
  double score = 0;
  int reads = 0; // readings the search made
  int moves = 0; // times the source moved
};

/// Scores a reading from its soft values; it must depend on their
/// magnitudes only.
using ReadingScore = std::function<double(const std::vector<double>& soft)>;

/// Reads the mark from a source (the soft values and the strip width are
/// what the search uses).
using SourceReader = std::function<GeodesicExtractResult(const SurfacePoint& source)>;

/// The compass search with the caller's reading (geodesic-private reads a
/// region between recorded bounds).
RefinedReading RefineSource(const TriMeshView& mesh,
  const TriangleBvh& bvh,
  const SurfacePoint& start,
  GeodesicExtractResult first,
  const SourceReader& read,
  const ReadingScore& score,
  const SourceSearchOptions& search);

/// Compass search from `start` (read as `first`): the eight points at the
/// current step around the source, in its face's tangent plane, projected
/// onto the surface (bvh, of mesh); the best strictly better one becomes
/// the source, else the step halves. Deterministic: fixed order, ties kept.
RefinedReading RefineGeodesicSource(FastMarching& marching,
  const TriMeshView& mesh,
  const TriangleBvh& bvh,
  const SurfacePoint& start,
  GeodesicExtractResult first,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& options,
  const ReadingScore& score,
  const SourceSearchOptions& search);
} // namespace meshmark
