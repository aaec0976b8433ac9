// SPDX-License-Identifier: GPL-3.0-or-later
// The trace's index (batch/trace_index.h): the nearest registered shapes
// are those a scan finds, and the coded codewords' distances.
#include "crypto/detection.h"
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "trace.h"
#include "trace_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace meshmark;

namespace
{
std::vector<std::pair<double, std::string>> Scan(
  const std::vector<std::pair<std::string, std::vector<double>>>& shapes,
  const std::vector<double>& q,
  std::size_t k)
{
  std::vector<std::pair<double, std::string>> all;
  for (const auto& s : shapes)
    all.push_back({ ShapeDistance(q, s.second), s.first });
  std::sort(all.begin(), all.end());
  if (all.size() > k)
    all.resize(k);
  return all;
}
} // namespace

// 10,000 shapes like the summaries (three eigenvalue shares and an area
// ratio), some with values below the 1e-3 floor, a few negative, a few of
// another length or not finite: the k-d tree returns what a scan returns.
TEST(ShapeIndex, NearestAreTheScansNearest)
{
  KeyedStream ks("seed:shape-index", "test");
  std::vector<std::pair<std::string, std::vector<double>>> shapes;
  for (int i = 0; i < 10000; ++i)
  {
    std::vector<double> d(4);
    for (auto& x : d)
      x = ks.NextDouble() * (ks.NextBelow(20) == 0 ? 0.002 : 1.0);
    if (i % 997 == 0)
      d[1] = -d[1];
    if (i % 1999 == 0)
      d.push_back(0.5);
    if (i % 4999 == 0)
      d[2] = std::nan("");
    shapes.push_back({ "m" + std::to_string(i), d });
  }
  const ShapeIndex index(shapes);
  EXPECT_EQ(index.Size(), 10000u);
  for (int t = 0; t < 200; ++t)
  {
    std::vector<double> q(4);
    for (auto& x : q)
      x = ks.NextDouble() * (t % 10 == 0 ? 0.002 : 1.0);
    // A shape of the index, moved a little (a suspect of it).
    if (t % 3 == 0)
    {
      q = shapes[static_cast<std::size_t>(ks.NextBelow(shapes.size()))].second;
      q.resize(4);
      for (auto& x : q)
        x *= 1 + 0.05 * (ks.NextDouble() - 0.5);
    }
    for (std::size_t k : { 1u, 8u, 40u })
    {
      const auto got = index.Nearest(q, k), want = Scan(shapes, q, k);
      ASSERT_EQ(got.size(), want.size());
      for (std::size_t i = 0; i < got.size(); ++i)
      {
        EXPECT_EQ(got[i].second, want[i].second) << "query " << t << ", k " << k << ", rank " << i;
        EXPECT_EQ(got[i].first, want[i].first);
      }
    }
  }
  // Another length than the index's: every shape is infinitely far.
  const auto other = index.Nearest({ 0.1, 0.2 }, 3);
  ASSERT_EQ(other.size(), 3u);
  EXPECT_TRUE(std::isinf(other.back().first));
  EXPECT_TRUE(ShapeIndex().Nearest({ 0.1, 0.2, 0.3, 0.4 }, 5).empty());
}

// With error correction, the coded codewords of an extended BCH code stay
// linear (the CRC affine, the convolutional code linear): their distances,
// counted from codeword 0, are every pair's, and none is 0.
TEST(TraceNeighbours, CodedDistancesArePairwise)
{
  const std::size_t raw = 172, payload = EccPayloadBits(raw), licensees = 200;
  const auto counts = NeighbourCounts("neighbour key", licensees, raw, true);
  ASSERT_TRUE(counts);
  ASSERT_EQ(counts->size(), raw + 1);
  EXPECT_EQ((*counts)[0], 0);
  double total = 0;
  for (double c : *counts)
    total += c;
  EXPECT_EQ(total, 255); // every XOR below 256
  const auto codes = LicenseeCodewords("neighbour key", licensees, payload);
  std::vector<Bits> coded;
  for (const auto& c : codes)
    coded.push_back(ExpectedRawBits(BitsToHex(c), raw, true));
  std::vector<double> pairs(raw + 1, 0.0);
  std::size_t smallest = raw;
  for (std::size_t a = 0; a < licensees; ++a)
    for (std::size_t b = a + 1; b < licensees; ++b)
    {
      std::size_t w = 0;
      for (std::size_t t = 0; t < raw; ++t)
        w += coded[a][t] != coded[b][t];
      smallest = std::min(smallest, w);
      // Each pair's distance is one the counts hold.
      EXPECT_GT((*counts)[w], 0) << a << "," << b << ": " << w;
    }
  std::size_t first = 0;
  while ((*counts)[first] == 0)
    ++first;
  EXPECT_LE(first, smallest);
  // Within Reed-Muller, no neighbour bound.
  EXPECT_FALSE(NeighbourCounts("neighbour key", 64, 64, false));
  EXPECT_TRUE(NeighbourCounts("neighbour key", 65, 64, false));
}
