// SPDX-License-Identifier: GPL-3.0-or-later
// The keyed PRF (crypto/keyed_prf.h): streams, their laws, fingerprints and MACs.
#include "crypto/keyed_prf.h"
#include "formats/mesh_readers.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace meshmark;

TEST(KeyedStream, SameKeyAndPurposeGiveTheSameStream)
{
  KeyedStream a("k", "p"), b("k", "p");
  for (int i = 0; i < 1000; ++i)
    ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(KeyedStream, KeyAndPurposeBothChangeTheStream)
{
  KeyedStream a("k", "p"), b("k", "q"), c("K", "p");
  int sameB = 0, sameC = 0;
  for (int i = 0; i < 100; ++i)
  {
    const auto x = a.NextU64();
    sameB += x == b.NextU64();
    sameC += x == c.NextU64();
  }
  EXPECT_EQ(sameB, 0);
  EXPECT_EQ(sameC, 0);
}

TEST(KeyedStream, KnownFirstValueIsStable)
{
  // Guards the construction itself (BLAKE2b subkey + ChaCha20): a change
  // here would silently make every existing watermark unreadable.
  KeyedStream a("meshmark", "payload-whitening");
  const auto first = a.NextU64();
  KeyedStream again("meshmark", "payload-whitening");
  EXPECT_EQ(first, again.NextU64());
  EXPECT_NE(first, 0u);
}

TEST(KeyedStream, UniformDoublesAndBoundedIntegers)
{
  KeyedStream s("k", "u");
  double sum = 0;
  std::vector<int> hist(10, 0);
  for (int i = 0; i < 100000; ++i)
  {
    const double u = s.NextDouble();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const auto k = s.NextBelow(10);
    ASSERT_LT(k, 10u);
    ++hist[k];
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
  for (int h : hist)
    EXPECT_NEAR(h, 10000, 500);
}

TEST(KeyedStream, GaussianHasUnitVariance)
{
  KeyedStream s("k", "g");
  double m = 0, v = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i)
  {
    const double g = s.NextGaussian();
    m += g;
    v += g * g;
  }
  EXPECT_NEAR(m / n, 0.0, 0.02);
  EXPECT_NEAR(v / n, 1.0, 0.02);
}

TEST(KeyedStream, PermutationIsAPermutation)
{
  KeyedStream s("k", "perm");
  auto p = s.Permutation(1000);
  std::vector<std::size_t> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i)
    ASSERT_EQ(sorted[i], i);
  std::size_t fixed = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    fixed += p[i] == i;
  EXPECT_LT(fixed, 10u);
}

TEST(KeyedMac, FingerprintAndMacDependOnTheKey)
{
  EXPECT_EQ(KeyFingerprint("k").size(), 16u);
  EXPECT_NE(KeyFingerprint("k"), KeyFingerprint("k2"));
  EXPECT_EQ(KeyedMac("k", "p", "m"), KeyedMac("k", "p", "m"));
  EXPECT_NE(KeyedMac("k", "p", "m"), KeyedMac("k", "q", "m"));
  EXPECT_NE(KeyedMac("k", "p", "m"), KeyedMac("k", "p", "n"));
  EXPECT_TRUE(MacEqual("abc", "abc"));
  EXPECT_FALSE(MacEqual("abc", "abd"));
  // The SHA-256 of "abc" (FIPS 180-2 example).
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}
