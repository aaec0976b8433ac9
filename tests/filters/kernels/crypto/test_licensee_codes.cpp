// SPDX-License-Identifier: GPL-3.0-or-later
// The licensees' codewords (crypto/licensee_codes.h).
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace meshmark;

// The first-order Reed-Muller construction the registries issued before
// the extended BCH code: the same keyed permutation and mask, block j the
// linear function of index mod 2^kj.
Bits ReedMullerCodeword(const std::string& key, std::size_t index, std::size_t nbits)
{
  Bits plain;
  for (std::size_t left = nbits; left > 0;)
  {
    std::size_t block = 1;
    while (block <= left / 2)
      block *= 2;
    for (std::size_t x = 0; x < block; ++x)
      plain.push_back(static_cast<std::uint8_t>(__builtin_popcountll((index % block) & x) & 1));
    left -= block;
  }
  const auto perm = KeyedStream(key, "licensee-codeword-permutation").Permutation(nbits);
  const Bits mask = KeyedStream(key, "licensee-codeword-mask").Bits(nbits);
  Bits code(nbits);
  for (std::size_t t = 0; t < nbits; ++t)
    code[perm[t]] = static_cast<std::uint8_t>(plain[t] ^ mask[perm[t]]);
  return code;
}

std::size_t Distance(const Bits& a, const Bits& b)
{
  std::size_t d = 0;
  for (std::size_t t = 0; t < a.size(); ++t)
    d += a[t] != b[t];
  return d;
}

// Licensees already in a registry keep their codewords: below the largest
// block's size the code is the Reed-Muller code it extends.
TEST(LicenseeCodes, TheFirstLicenseesKeepTheirReedMullerCodewords)
{
  for (std::size_t n : { 8u, 48u, 64u, 100u, 128u, 163u })
  {
    std::size_t block = 1;
    while (block <= n / 2)
      block *= 2;
    for (std::size_t i = 0; i < block; ++i)
      ASSERT_EQ(LicenseeCodeword("registry key", i, n), ReedMullerCodeword("registry key", i, n))
        << n << " bits, licensee " << i;
    // Beyond, new codewords.
    if (MaxLicensees(n) > block)
      EXPECT_NE(
        LicenseeCodeword("registry key", block, n), ReedMullerCodeword("registry key", block, n));
  }
}

// Every pair exactly N/2 apart (orthogonal in +-1 form) for N a power of
// two and up to N licensees, whatever the key.
TEST(LicenseeCodes, PairsAreHalfTheBitsApartForPowersOfTwo)
{
  for (const std::string key : { "k1", "another key", "" })
    for (std::size_t n : { 8u, 64u, 128u })
    {
      std::vector<Bits> codes;
      for (std::size_t i = 0; i < n; ++i)
        codes.push_back(LicenseeCodeword(key, i, n));
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b)
          ASSERT_EQ(Distance(codes[a], codes[b]), n / 2)
            << "key '" << key << "', n " << n << ", pair " << a << "," << b;
      EXPECT_EQ(MinimumDistance(key, n, n), n / 2);
    }
  // A plain random code of 50 words of 64 bits reaches about 19: the
  // construction gives the Plotkin bound, 32.
  EXPECT_EQ(MinimumDistance("catalogue key", 50, 64), 32u);
}

// The nested extended BCH codes without the complement: at 64 bits
// [64, 15, 24] (32,768 licensees) and [64, 17, 22] (131,072); [128, 21,
// 48]; [32, 10, 12]; [16, 6, 6]: the distances measured over every
// codeword, not taken from the construction.
TEST(LicenseeCodes, ExtendedBchDistances)
{
  EXPECT_EQ(MaxLicensees(64), 131072u);
  EXPECT_EQ(MinimumDistance("k", 131072, 64), 22u);
  EXPECT_EQ(MinimumDistance("k", 65536, 64), 22u);
  EXPECT_EQ(MinimumDistance("k", 32768, 64), 24u);
  EXPECT_EQ(MinimumDistance("k", 128, 64), 28u); // [64, 7, 28]
  EXPECT_EQ(MaxLicensees(128), std::size_t{ 1 } << 21);
  EXPECT_EQ(MinimumDistance("k", MaxLicensees(128), 128), 48u);
  EXPECT_EQ(MaxLicensees(32), 1024u);
  EXPECT_EQ(MinimumDistance("k", 1024, 32), 12u);
  EXPECT_EQ(MaxLicensees(16), 64u);
  EXPECT_EQ(MinimumDistance("k", 64, 16), 6u);
  // No complements: no two codewords are far apart either (a reading of
  // a guilty copy with every bit inverted would be an innocent's).
  const auto counts = DistanceCounts(131072, 64);
  for (std::size_t w = 43; w <= 64; ++w)
    EXPECT_EQ(counts[w], 0) << w;
  // At every size and count the measured distance reaches the guarantee,
  // and the guarantee stays at a third of the largest block or more
  // (3/8 below 64 bits).
  for (std::size_t n : { 8u, 16u, 32u, 48u, 64u, 100u, 128u, 172u, 256u, 512u, 1024u, 4096u })
    for (std::size_t l = 2; l <= std::min<std::size_t>(MaxLicensees(n), 1u << 16); l *= 2)
    {
      const std::size_t g = GuaranteedDistance(l, n);
      std::size_t block = 1;
      while (block <= n / 2)
        block *= 2;
      EXPECT_GE((block < 64 ? 8 : 3) * g, (block < 64 ? 3 : 1) * block)
        << n << " bits, " << l << " licensees";
      EXPECT_GE(MinimumDistance("k", l, n), g) << n << " bits, " << l << " licensees";
    }
}

// The trace's bound on accusing an innocent by hard agreement: fair coins
// for a copy of nobody's, plus the innocents near a guilty licensee.
TEST(LicenseeCodes, NeighbourBound)
{
  // An innocent at distance 2 of 8 bits: with 2 errors, both where it
  // differs (probability 1/C(8,2)), it agrees in every bit.
  std::vector<double> counts(9, 0.0);
  counts[2] = 1;
  EXPECT_NEAR(NeighbourAccusationBound(counts, 8, 8), 1.0 / 28.0, 1e-12);
  // Agreeing in 6 of 8 or more: no error needed.
  EXPECT_EQ(NeighbourAccusationBound(counts, 8, 6), 1.0);
  // Simulated: 64 bits, a [64, 17, 22] neighbourhood, errors at random
  // positions; the bound holds whatever the number of errors.
  const auto near = DistanceCounts(131072, 64);
  const double b = NeighbourAccusationBound(near, 64, 59);
  EXPECT_LT(b, 1e-6);
  EXPECT_GT(b, 0);
  EXPECT_LE(HardAccusationBound(&near, 64, 59, 131072, 1), 1e-6);
  EXPECT_GT(HardAccusationBound(&near, 64, 58, 131072, 1), 1e-6);
  EXPECT_FALSE(BeyondReedMuller(64, 64));
  EXPECT_TRUE(BeyondReedMuller(65, 64));
}

// MinimumDistance, computed from the code's linearity, is the distance of
// the issued codewords themselves, counted pair by pair.
TEST(LicenseeCodes, MinimumDistanceIsThePairwiseMinimum)
{
  for (std::size_t n : { 64u, 100u, 40u })
    for (std::size_t l : { 3u, 65u, 129u, 300u })
    {
      if (l > MaxLicensees(n))
        continue;
      std::vector<Bits> codes;
      for (std::size_t i = 0; i < l; ++i)
        codes.push_back(LicenseeCodeword("pairwise", i, n));
      std::size_t best = n;
      for (std::size_t a = 0; a < l; ++a)
        for (std::size_t b = a + 1; b < l; ++b)
          best = std::min(best, Distance(codes[a], codes[b]));
      EXPECT_EQ(MinimumDistance("pairwise", l, n), best) << n << " bits, " << l << " licensees";
    }
}

TEST(LicenseeCodes, KeyedAndBounded)
{
  // The mask and permutation come from the key: other keys, other words,
  // and each word looks like fair coins (about half ones).
  std::size_t same = 0, ones = 0;
  for (std::size_t i = 0; i < 1000; ++i)
  {
    const Bits a = LicenseeCodeword("key A", i * 65, 64), b = LicenseeCodeword("key B", i * 65, 64);
    same += a == b;
    ones += static_cast<std::size_t>(std::count(a.begin(), a.end(), 1));
  }
  EXPECT_EQ(same, 0u);
  EXPECT_NEAR(static_cast<double>(ones) / (1000.0 * 64.0), 0.5, 0.02);
  EXPECT_THROW(LicenseeCodeword("k", 131072, 64), std::invalid_argument);
  EXPECT_THROW(LicenseeCodeword("k", 0, 0), std::invalid_argument);
  EXPECT_THROW(MinimumDistance("k", 131073, 64), std::invalid_argument);
  EXPECT_EQ(MaxLicensees(100), 131072u);
  EXPECT_EQ(MaxLicensees(1), 1u);
  // At most 2^24 licensees (a trace enumerates their distances).
  EXPECT_EQ(MaxLicensees(4096), std::size_t{ 1 } << 24);
  EXPECT_EQ(MaxLicensees(256), std::size_t{ 1 } << 24);
  EXPECT_EQ(MaxLicensees(EccPayloadBits(172)), 131072u);
  // Not a power of two: 48 = 32 + 16 bits; up to 16 licensees both blocks
  // separate them (distance 24 = N/2), beyond that the 32-bit block alone.
  EXPECT_EQ(MinimumDistance("k", 16, 48), 24u);
  EXPECT_GE(MinimumDistance("k", 32, 48), 16u);
  EXPECT_EQ(LicenseeCodeword("k", 5, 64), LicenseeCodeword("k", 5, 64));
}

TEST(LicenseeCodes, ManyAtOnceAreTheSameCodewords)
{
  const auto all = LicenseeCodewords("many", 3000, 100);
  ASSERT_EQ(all.size(), 3000u);
  for (std::size_t i : { 0u, 1u, 63u, 64u, 127u, 128u, 1000u, 2999u })
    EXPECT_EQ(all[i], LicenseeCodeword("many", i, 100)) << i;
  EXPECT_THROW(LicenseeCodewords("many", 131073, 64), std::invalid_argument);
}
