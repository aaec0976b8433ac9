// SPDX-License-Identifier: GPL-3.0-or-later
// The licensees' codewords (crypto/licensee_codes.h).
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace meshmark;

// Licensee codewords: every pair exactly N/2 apart (orthogonal in +-1 form)
// for N a power of two and up to N licensees, whatever the key.
TEST(LicenseeCodes, PairsAreHalfTheBitsApartForPowersOfTwo)
{
  for (const std::string key : { "k1", "another key", "" })
    for (std::size_t n : { 8u, 64u, 128u })
    {
      ASSERT_EQ(MaxLicensees(n), n);
      std::vector<Bits> codes;
      for (std::size_t i = 0; i < n; ++i)
        codes.push_back(LicenseeCodeword(key, i, n));
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b)
        {
          std::size_t d = 0;
          for (std::size_t t = 0; t < n; ++t)
            d += codes[a][t] != codes[b][t];
          ASSERT_EQ(d, n / 2) << "key '" << key << "', n " << n << ", pair " << a << "," << b;
        }
      EXPECT_EQ(MinimumDistance(key, n, n), n / 2);
    }
  // A plain random code of 50 words of 64 bits reaches about 19: the
  // construction gives the Plotkin bound, 32.
  EXPECT_EQ(MinimumDistance("catalogue key", 50, 64), 32u);
}

TEST(LicenseeCodes, KeyedAndBounded)
{
  // The mask and permutation come from the key: other keys, other words,
  // and each word looks like fair coins (about half ones).
  std::size_t same = 0, ones = 0;
  for (std::size_t i = 0; i < 64; ++i)
  {
    const Bits a = LicenseeCodeword("key A", i, 64), b = LicenseeCodeword("key B", i, 64);
    same += a == b;
    ones += static_cast<std::size_t>(std::count(a.begin(), a.end(), 1));
  }
  EXPECT_EQ(same, 0u);
  EXPECT_NEAR(static_cast<double>(ones) / (64.0 * 64.0), 0.5, 0.05);
  EXPECT_THROW(LicenseeCodeword("k", 64, 64), std::invalid_argument);
  EXPECT_THROW(LicenseeCodeword("k", 0, 0), std::invalid_argument);
  EXPECT_EQ(MaxLicensees(100), 64u);
  EXPECT_EQ(MaxLicensees(EccPayloadBits(172)), 64u);
  // Not a power of two: 48 = 32 + 16 bits; up to 16 licensees both blocks
  // separate them (distance 24 = N/2), beyond that the 32-bit block alone.
  EXPECT_EQ(MinimumDistance("k", 16, 48), 24u);
  EXPECT_GE(MinimumDistance("k", 32, 48), 16u);
  EXPECT_EQ(LicenseeCodeword("k", 5, 64), LicenseeCodeword("k", 5, 64));
}
