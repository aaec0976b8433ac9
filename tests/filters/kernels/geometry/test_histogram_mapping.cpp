// SPDX-License-Identifier: GPL-3.0-or-later
// Histogram mapping (geometry/histogram_mapping.h).
#include "crypto/keyed_prf.h"
#include "formats/mesh_readers.h"
#include "geometry/histogram_mapping.h"

#include <gtest/gtest.h>

using namespace meshmark;

TEST(HistogramMapping, ReachesTargetsInBothDirections)
{
  KeyedStream rng("seed", "mapping");
  std::vector<double> y(500), w(500);
  for (auto& v : y)
    v = rng.NextDouble();
  for (auto& v : w)
    v = 0.5 + rng.NextDouble();
  const double s1 = MappedMoment(y.data(), w.data(), y.size(), 1.0);
  for (double target : { s1 + 0.05, s1 - 0.05, 0.9, 0.1 })
  {
    const MappingSolution sol = SolveMappingExponent(y.data(), w.data(), y.size(), target);
    EXPECT_TRUE(sol.reached);
    EXPECT_NEAR(MappedMoment(y.data(), w.data(), y.size(), sol.k), target, 1e-9);
    EXPECT_EQ(sol.k<1.0, target> s1);
  }
}

TEST(HistogramMapping, UnreachableTargetIsReported)
{
  std::vector<double> y = { 0.0, 0.0, 0.5 };
  // At most one third of the weight can reach 1: 0.9 is out of range.
  const MappingSolution sol = SolveMappingExponent(y.data(), nullptr, y.size(), 0.9);
  EXPECT_FALSE(sol.reached);
}
