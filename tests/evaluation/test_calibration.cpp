// SPDX-License-Identifier: GPL-3.0-or-later
// Calibration to an operating point (evaluation/calibration.h).
#include "calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace meshmark;

TEST(Calibration, StrengthStepsDownWhileThatLeavesFewerBitsUnreached)
{
  // Unreached bits fall with the strength down to 0.15, then rise again.
  auto unreached = [](double a)
  { return static_cast<int>(std::lround(std::fabs(a - 0.15) * 100)); };
  const auto r = ReduceWhileUnreached(unreached, 0.45);
  EXPECT_NEAR(r.first, 0.45 * 0.75 * 0.75 * 0.75 * 0.75, 1e-12); // 0.142, then 0.107 is worse
  EXPECT_EQ(r.second, unreached(r.first));
  // A step that does not help does not end the search: the next may leave
  // none (man.off, ProMean: 6 unreached at 0.15, 3 at 0.11, 0 at 0.08).
  const std::map<int, int> noisy{ { 45, 3 }, { 34, 3 }, { 25, 0 }, { 19, 0 } };
  const auto past = ReduceWhileUnreached(
    [&](double a) { return noisy.at(static_cast<int>(std::lround(a * 100))); }, 0.45);
  EXPECT_NEAR(past.first, 0.45 * 0.75 * 0.75, 1e-12);
  EXPECT_EQ(past.second, 0);
  // Nothing unreached: the calibrated strength stays.
  const auto same = ReduceWhileUnreached([](double) { return 0; }, 0.3);
  EXPECT_EQ(same.first, 0.3);
  EXPECT_EQ(same.second, 0);
}
