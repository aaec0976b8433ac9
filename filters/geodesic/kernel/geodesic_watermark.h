// SPDX-License-Identifier: GPL-3.0-or-later
// Geodesic front propagation watermark of Luo & Bors (IEEE TIP 2011):
// histograms of geodesic distances from a key-driven source, one bit per
// iso-geodesic strip (ProMean: strip mean vs 1/2; ProVar: second moment vs
// 1/3), embedded by the vertex placement scheme (VPS): in front order, each
// strip vertex slides over the surface along the front's direction until
// fast marching gives it its target distance.
//
// Our VPS: the vertex starts at its original place and moves by s along the
// propagation direction; the point is projected back onto the original
// triangles around the vertex (so it stays on the input surface), and s is
// corrected from the distance that fast marching computes there from the
// already accepted vertices (at most max_iterations steps). The goal is the
// distance the front brings plus the mark's offset (mapped minus original
// distance), not the original distance itself: the field the moved
// vertices leave drifts a little, and the blind reading takes its strips
// from the result's own distances. The move is bounded by max_step times
// the shortest edge at the vertex, and halved while any triangle around it
// would flip. Each pass places the vertices anew from the original
// surface, with per-vertex corrections measured on the previous result.
//
// Strips: dmin and dmax are the distances below which the fractions trim
// and 1 - trim of the surface's area lie (area-weighted quantiles, vertex
// areas = a third of the incident triangles): the few vertices nearest the
// source and at the far extremity are ignored, and resampling the surface
// (simplification, subdivision, remeshing) hardly moves the quantiles,
// where a vertex-count quantile or the farthest vertex would move with the
// vertex density. N strips of equal width between them. The two vertices
// that define dmin and dmax, the vertices outside (dmin, dmax) and the
// source triangle's corners are never moved, so the strips found at
// extraction are the ones used at embedding.
#pragma once

#include "geometry/fast_marching.h"
#include "geometry/histogram_mapping.h"
#include "mesh/mesh_types.h"

#include "mesh/parallel_for.h"
#include <cstdint>
#include <functional>

#include <string>
#include <vector>

namespace meshmark
{
/// Strengths (alpha): defaults, the largest accepted (ProMean's strip mean
/// is 1/2 +- alpha, ProVar's second moment 1/3 +- alpha/3, so alpha < 1),
/// and the top of the calibration search.
constexpr double kProMeanDefaultStrength = 0.1;
constexpr double kProVarDefaultStrength = 0.2;
constexpr double kProMeanMaxStrength = 0.49;
constexpr double kProVarMaxStrength = 0.98;
constexpr double kProMeanCalibrationCeiling = 0.45;
constexpr double kProVarCalibrationCeiling = 0.9;
// geodesic-robust: ProVar's strips at a strength that spends the
// perceptual budget (bunny00: MSDM2 0.08, MRMS 0.002 %, against 0.03 and
// 0.001 % at 0.2), its reading's source refined (geodesic_sync.h).
constexpr double kRobustGeodesicDefaultStrength = 0.7;

struct GeodesicOptions
{
  HistogramStatistic statistic = HistogramStatistic::Mean;
  double strength = kProMeanDefaultStrength; // alpha
  double trim = 0.01;                        // fraction of the area ignored at each end
  int max_passes = 4;                        // embed, verify blind, strengthen failing strips
  int max_iterations = 50;                   // VPS steps per vertex (the paper's limit)
  double max_step = 1.0;                     // bound of a move, in shortest incident edges
  bool equal_area = false;                   // strips of equal area instead of equal width
  // Obtuse angles split by unfolding in the method's fast marching. Off by
  // default: a split makes a vertex's distance depend on vertices across
  // the opposite edge, which the placement moves afterwards, so extraction
  // would not measure the distances the placement reached (measured on
  // cow.off: 0.10 strip widths apart on average with splits, 0.0006
  // without), while the accuracy hardly differs (see the tests).
  bool unfold_obtuse = false;
  // Set (to a runner with two threads or more): the first march runs
  // beside the placement's set-up. The results are the same without.
  ParallelFor parallel;
  // The vertices that carry the mark (one flag per vertex), empty for all:
  // the strips, the targets and the verification count only these, and
  // only these move (geodesic-private's regions, geodesic_private.h).
  std::vector<char> region;
};

struct GeodesicStrips
{
  double dmin = 0, dmax = 0;
  Index vmin = -1, vmax = -1; // the vertices that define dmin and dmax
  std::vector<int> strip_of;  // -1 outside the strips
  std::size_t num_strips = 0;
  std::vector<double> bounds; // num_strips + 1 strip boundaries, dmin to dmax
  double Lower(std::size_t b) const { return bounds[b]; }
  double Upper(std::size_t b) const { return bounds[b + 1]; }
};

/// Strengths lie below this: 0.5 for ProMean, 1 for ProVar.
double MaxGeodesicStrength(HistogramStatistic statistic);

/// surface: the mesh the distances live on, for area quantiles of the
/// piecewise-linear distance field (the method's choice: vertex moves
/// within the surface hardly change them); nullptr: vertex-count ranks.
GeodesicStrips BuildGeodesicStrips(const std::vector<double>& distance,
  std::size_t num_strips,
  double trim,
  const TriMeshView* surface,
  bool equal_area = false);

/// Strip of bit i = assignment[i]: a key-driven permutation.
std::vector<std::size_t> GeodesicStripAssignment(const std::string& key, std::size_t num_bits);

/// Per-strip statistic in soft units (+-1 at the strength).
std::vector<double> StripSoftValues(const std::vector<double>& distance,
  const GeodesicStrips& strips,
  const GeodesicOptions& options);

/// Finds the source on a mesh with the given coordinates (the caller's
/// alignment and line intersection); the topology is the embedded mesh's.
using SourceFinder = std::function<SurfacePoint(const std::vector<double>& xyz)>;

struct GeodesicEmbedResult
{
  std::vector<double> xyz;        // 3 V: the marked coordinates (same topology)
  std::vector<int> strip_of;      // V: strip of each vertex on the result, -1 outside
  std::vector<double> distance;   // V: geodesic distance on the result (inf: unreached)
  std::vector<double> strip_soft; // N: blind statistic per strip on the result
  int passes = 0;
  std::size_t strips_unreached = 0;     // strips not carrying their bit at the end
  std::size_t vertices_unreached = 0;   // strip vertices short of their target
  std::size_t vertices_unreachable = 0; // on components the front never reaches
  SurfacePoint source;                  // the source the result is read from
  double dmin = 0, dmax = 0;            // the result's strips span [dmin, dmax]
};

/// Luo & Bors' embedding (ProMean or ProVar by options.statistic).
/// Inputs: mesh, V vertices and F triangles (0 <= tri[i] < V); bits, N
/// values 0/1 (already whitened); assignment, N distinct strips in
/// [0, N) (GeodesicStripAssignment); find_source, called on the original
/// and on each pass's result (3 V coordinates) for the source.
/// Preconditions: N >= 1, 0 < options.strength < MaxGeodesicStrength.
/// Throws std::invalid_argument for those, InputError when fewer than 4 N
/// vertices lie in the strips the front reaches. Deterministic: the same
/// output bytes whatever options.parallel.
GeodesicEmbedResult GeodesicEmbed(const TriMeshView& mesh,
  const std::vector<std::uint8_t>& bits,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& options,
  const SourceFinder& find_source);

struct GeodesicExtractResult
{
  std::vector<double> soft;     // N: one per bit, > 0 reads 1, +-1 at the strength
  std::vector<int> strip_of;    // V: strip of each vertex, -1 outside
  std::vector<double> distance; // V: geodesic distance from the source
  double strip_width = 0;       // (dmax - dmin) / N of the strips read
};

/// The blind reading: the strips of the distances from source (a point on
/// face source.face, 0 <= face < F), the statistic of strip assignment[i]
/// as bit i. assignment: N distinct strips in [0, N). No key: the caller
/// removes the whitening.
GeodesicExtractResult GeodesicExtract(const TriMeshView& mesh,
  const SurfacePoint& source,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& options);

/// The same with the caller's fast marching over mesh (set up once for
/// several sources: its unfold setting is the one used).
GeodesicExtractResult GeodesicExtract(FastMarching& marching,
  const TriMeshView& mesh,
  const SurfacePoint& source,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& options);
} // namespace meshmark
