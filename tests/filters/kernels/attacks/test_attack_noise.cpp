// SPDX-License-Identifier: GPL-3.0-or-later
// The noise attack's kernel (attacks/attack_noise.h).
#include "attacks/attack_noise.h"
#include "crypto/keyed_prf.h"
#include "formats/mesh_readers.h"
#include "geometry/mesh_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace meshmark;

TEST(Attacks, UniformNoiseAmplitudeIsInPercentOfMeanDistance)
{
  std::vector<double> xyz(3000);
  KeyedStream rng("seed", "pts");
  for (auto& v : xyz)
    v = rng.NextDouble();
  const double d = MeanDistanceToCentroid(xyz.data(), 1000);
  std::vector<double> noisy = xyz;
  AddNoise(noisy.data(), 1000, 0.5, NoiseDistribution::Uniform, 3);
  double mx = 0;
  for (std::size_t i = 0; i < xyz.size(); ++i)
    mx = std::max(mx, std::fabs(noisy[i] - xyz[i]));
  EXPECT_LE(mx, 0.005 * d * (1 + 1e-12));
  EXPECT_GT(mx, 0.0045 * d);
  std::vector<double> again = xyz;
  AddNoise(again.data(), 1000, 0.5, NoiseDistribution::Uniform, 3);
  EXPECT_EQ(again, noisy);
}
