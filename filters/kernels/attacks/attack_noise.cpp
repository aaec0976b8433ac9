// SPDX-License-Identifier: GPL-3.0-or-later
#include "attacks/attack_noise.h"

#include "crypto/keyed_prf.h"
#include "geometry/mesh_geometry.h"

namespace meshmark
{
void AddNoise(double* xyz,
  std::size_t n,
  double amplitude_percent,
  NoiseDistribution dist,
  std::uint64_t seed)
{
  const double a = amplitude_percent / 100.0 * MeanDistanceToCentroid(xyz, n);
  KeyedStream rng(SeedKey(seed), "attack-noise");
  for (std::size_t i = 0; i < 3 * n; ++i)
    xyz[i] += dist == NoiseDistribution::Uniform ? a * (2.0 * rng.NextDouble() - 1.0)
                                                 : a * rng.NextGaussian();
}
} // namespace meshmark
