// SPDX-License-Identifier: GPL-3.0-or-later
#include "attacks/attack_similarity.h"

#include "crypto/keyed_prf.h"

#include <cmath>

namespace meshmark
{
Similarity DrawSimilarity(std::uint64_t seed, double d)
{
  KeyedStream rng(SeedKey(seed), "attack-similarity");
  const auto u = rng.NextUnitVector();
  const double angle = 2.0 * M_PI * rng.NextDouble();
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  Similarity sim;
  // Rodrigues' rotation about axis u.
  sim.rotation = { t * u[0] * u[0] + c,
    t * u[0] * u[1] - s * u[2],
    t * u[0] * u[2] + s * u[1],
    t * u[0] * u[1] + s * u[2],
    t * u[1] * u[1] + c,
    t * u[1] * u[2] - s * u[0],
    t * u[0] * u[2] - s * u[1],
    t * u[1] * u[2] + s * u[0],
    t * u[2] * u[2] + c };
  for (double& v : sim.translation)
    v = (2.0 * rng.NextDouble() - 1.0) * 5.0 * d;
  sim.scale = std::pow(10.0, 2.0 * rng.NextDouble() - 1.0);
  return sim;
}

void ApplySimilarity(double* xyz, std::size_t n, const Similarity& s)
{
  const auto& R = s.rotation;
  for (std::size_t i = 0; i < n; ++i)
  {
    double* p = xyz + 3 * i;
    const double x = p[0], y = p[1], z = p[2];
    p[0] = s.scale * (R[0] * x + R[1] * y + R[2] * z) + s.translation[0];
    p[1] = s.scale * (R[3] * x + R[4] * y + R[5] * z) + s.translation[1];
    p[2] = s.scale * (R[6] * x + R[7] * y + R[8] * z) + s.translation[2];
  }
}
} // namespace meshmark
