// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark similarity attack: a random rotation (uniform axis, angle in
// [0, 360) degrees), a translation up to +-5 d per axis and a uniform scale
// in [0.1, 10] (log-uniform), d = mean vertex distance to the centroid.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace meshmark
{
struct Similarity
{
  std::array<double, 9> rotation; // row-major
  std::array<double, 3> translation;
  double scale = 1;
};

/// The transform drawn for a seed and a mesh scale d.
Similarity DrawSimilarity(std::uint64_t seed, double mean_distance);
/// p -> scale * R p + t, in place.
void ApplySimilarity(double* xyz, std::size_t n, const Similarity& s);
} // namespace meshmark
