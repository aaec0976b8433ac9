// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark noise attack: every coordinate += U[-A d, A d] (uniform) or
// N(0, (A d)^2) (Gaussian), d = mean vertex distance to the vertex centroid,
// A given in percent.
#pragma once

#include <cstddef>
#include <cstdint>

namespace meshmark
{
enum class NoiseDistribution
{
  Uniform,
  Gaussian
};

/// Adds noise in place to n vertices (xyz interleaved).
void AddNoise(double* xyz,
  std::size_t n,
  double amplitude_percent,
  NoiseDistribution dist,
  std::uint64_t seed);
} // namespace meshmark
