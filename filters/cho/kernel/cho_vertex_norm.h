// SPDX-License-Identifier: GPL-3.0-or-later
// Vertex-norm histogram watermark of Cho, Prost & Jung (IEEE TSP 2007),
// method I (bin means) and method II (bin variances).
#pragma once

#include "geometry/histogram_mapping.h"
#include "mesh/mesh_types.h"
#include "mesh/parallel_for.h"

#include <cstdint>
#include <functional>
#include <string>

namespace meshmark
{
// Method I (bin means, norms normalised to [0,1]) or method II (bin second
// moments, norms normalised to [-1,1]).
using ChoVariant = HistogramStatistic;

/// Strengths (the paper's alpha): the defaults of methods I and II, the
/// largest accepted (a bin statistic of 1/2 +- alpha stays inside (0, 1)),
/// and the top of the calibration search.
constexpr double kChoMeanDefaultStrength = 0.02;
constexpr double kChoVarianceDefaultStrength = 0.1;
constexpr double kChoMaxStrength = 0.49;
constexpr double kChoCalibrationCeiling = 0.45;

struct ChoOptions
{
  ChoVariant variant = ChoVariant::Mean;
  double strength = kChoMeanDefaultStrength; // alpha of the paper
  bool area_weighted = false;                // surface centre and area-weighted statistics
  int max_passes = 4;                        // re-embedding passes while the centre drifts
};

struct ChoEmbedResult
{
  std::vector<double> xyz;      // watermarked coordinates
  std::vector<int> vertex_bin;  // bin of each vertex in the final pass
  std::vector<double> bin_soft; // statistic per bin after embedding, soft units
  int passes = 0;
  std::size_t bins_unreached = 0; // bins whose target could not be met
};

struct ChoExtractResult
{
  std::vector<double> soft; // one per bit: > 0 means 1, +-1 = embedded strength
  std::vector<int> vertex_bin;
};

/// Bin of bit i = assignment[i]: a key-driven permutation of 0..N-1.
std::vector<std::size_t> ChoBinAssignment(const std::string& key, std::size_t num_bits);

/// Cho et al.'s embedding. Inputs: mesh, V vertices and F triangles
/// (0 <= tri[i] < V); bits, N values 0/1 (already whitened); assignment,
/// N distinct bins in [0, N) (ChoBinAssignment). Preconditions: N >= 1,
/// 0 < options.strength <= kChoMaxStrength; fewer vertices than bins leave
/// bins unreached (reported, not an error). Output: 3 V coordinates, the
/// same bytes whatever `parallel`.
ChoEmbedResult ChoEmbed(const TriMeshView& mesh,
  const std::vector<std::uint8_t>& bits,
  const std::vector<std::size_t>& assignment,
  const ChoOptions& options,
  const ParallelFor& parallel = SequentialFor);

/// The blind reading: N soft values (> 0 reads 1, +-1 at the strength) of
/// the bins assignment[i] of the vertex norms about the centre.
ChoExtractResult ChoExtract(const TriMeshView& mesh,
  const std::vector<std::size_t>& assignment,
  const ChoOptions& options);
} // namespace meshmark
