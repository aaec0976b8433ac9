// SPDX-License-Identifier: GPL-3.0-or-later
// The detection tests (crypto/detection.h): binomial tails, p-values under the null, soft
// agreement.
#include "crypto/detection.h"
#include "crypto/keyed_prf.h"
#include "crypto/payload_codec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace meshmark;

TEST(Detection, BinomialTailMatchesDirectSum)
{
  for (std::size_t n : { 1u, 8u, 64u, 172u })
    for (std::size_t k = 0; k <= n; k += (n > 20 ? 7 : 1))
    {
      long double s = 0;
      for (std::size_t j = k; j <= n; ++j)
      {
        long double c = 1;
        for (std::size_t i = 0; i < j; ++i)
          c = c * static_cast<long double>(n - i) / static_cast<long double>(i + 1);
        s += c;
      }
      const double want = static_cast<double>(s / std::pow(2.0L, static_cast<long double>(n)));
      EXPECT_NEAR(std::exp(LogBinomialUpperTail(n, k)) / want, 1.0, 1e-9) << n << " " << k;
    }
}

TEST(Detection, PValuesAreUniformOnRandomBitsAndSmallOnTheMark)
{
  // Random raw bits stand for a mesh without our mark: the randomised
  // p-value of the expected-payload test is uniform, so a fraction a of
  // them falls at or below a.
  const std::string key = "detection key";
  KeyedStream rng("test", "null bits");
  const int trials = 20000;
  int below[3] = { 0, 0, 0 };
  const double levels[3] = { 0.5, 0.1, 0.01 };
  for (int t = 0; t < trials; ++t)
  {
    ExtractedPayload got;
    got.bits = rng.Bits(64);
    const Detection d = Detect(key, got, "0123456789abcdef", false, 1e-6);
    for (int l = 0; l < 3; ++l)
      below[l] += d.p_value <= levels[l];
    EXPECT_FALSE(d.detected && t < 3);
  }
  for (int l = 0; l < 3; ++l)
  {
    const double sd = std::sqrt(levels[l] * (1 - levels[l]) / trials);
    EXPECT_NEAR(below[l] / double(trials), levels[l], 4 * sd) << levels[l];
  }
  // The payload's own bits: all 64 agree.
  ExtractedPayload marked;
  marked.bits = ParseHexBits("0123456789abcdef", 64);
  const Detection m = Detect(key, marked, "0123456789abcdef", false, 1e-6);
  EXPECT_EQ(m.agree, 64u);
  EXPECT_LT(m.p_value, 1e-18);
  EXPECT_TRUE(m.detected);
  // Without --expect or error correction there is nothing to test.
  EXPECT_EQ(Detect(key, marked, "", false, 1e-6).test, "none");
  EXPECT_EQ(Detect(key, marked, "", false, 1e-6).p_value, 1.0);
  EXPECT_THROW(Detect(key, marked, "", false, 0.0), std::invalid_argument);
}

TEST(Detection, PValuesAreUniformForOneReadingAgainstManyClaimedPayloads)
{
  // One copy read once (its bits fixed) and tested against many claimed
  // payloads, as the null trials of a private method do with one owner's
  // record: the p-value stays uniform, because the tie-break depends on the
  // claimed codeword too. (With a tie-break from the bits read alone, every
  // claim shared one U and the p-values fell on a lattice of 65 values.)
  const std::string key = "detection key";
  KeyedStream rng("test", "claimed payloads");
  ExtractedPayload got;
  got.bits = rng.Bits(64);
  const int trials = 20000;
  std::vector<double> p(trials);
  for (int t = 0; t < trials; ++t)
    p[static_cast<std::size_t>(t)] = Detect(key, got, BitsToHex(rng.Bits(64)), false, 1e-6).p_value;
  std::sort(p.begin(), p.end());
  double d = 0; // Kolmogorov-Smirnov statistic against the uniform law
  for (int i = 0; i < trials; ++i)
    d = std::max({ d,
      std::abs(p[static_cast<std::size_t>(i)] - i / double(trials)),
      std::abs(p[static_cast<std::size_t>(i)] - (i + 1) / double(trials)) });
  EXPECT_LT(d, 1.95 / std::sqrt(double(trials))); // the 0.1 % critical value
}

TEST(Detection, ErrorCorrectionTestIsConservativeOnRandomBits)
{
  const std::string key = "detection key";
  KeyedStream rng("test", "null soft");
  int crcPassed = 0, belowMilli = 0;
  for (int t = 0; t < 3000; ++t)
  {
    std::vector<double> soft(172);
    for (double& s : soft)
      s = rng.NextGaussian();
    const ExtractedPayload got = InterpretSoftBits(key, soft, true);
    crcPassed += got.decoded_ok;
    belowMilli += Detect(key, got, "", true, 1e-6).p_value <= 1e-3;
  }
  EXPECT_LE(belowMilli, 3); // at most the nominal 1e-3 of 3000
  EXPECT_LE(crcPassed, 3);
}

TEST(SoftAgreement, EqualWeightsGiveTheBinomialTail)
{
  const std::size_t n = 64;
  KeyedStream rng("test", "soft agreement equal");
  for (int trial = 0; trial < 20; ++trial)
  {
    std::vector<double> soft(n);
    Bits expected(n);
    std::size_t agree = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      soft[i] = rng.NextDouble() < 0.5 ? -2.5 : 2.5;
      expected[i] = rng.NextDouble() < 0.7 ? (soft[i] > 0) : (soft[i] <= 0);
      agree += (soft[i] > 0) == (expected[i] != 0);
    }
    const double want = std::exp(LogBinomialUpperTail(n, agree));
    EXPECT_NEAR(SoftAgreementTest(soft).PValue(expected) / want, 1.0, 1e-9) << agree;
  }
}

TEST(SoftAgreement, ConservativeUnderTheNullWithUnequalWeights)
{
  const std::size_t n = 64, trials = 20000;
  KeyedStream rng("test", "soft agreement null");
  std::size_t below[3] = { 0, 0, 0 };
  const double alpha[3] = { 0.1, 0.01, 0.001 };
  for (std::size_t t = 0; t < trials; ++t)
  {
    std::vector<double> soft(n);
    Bits expected(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const double w = std::exp(2 * rng.NextGaussian()); // very unequal magnitudes
      soft[i] = rng.NextDouble() < 0.5 ? -w : w;
      expected[i] = rng.NextDouble() < 0.5 ? 1 : 0; // independent of the signs: the null
    }
    const double p = SoftAgreementTest(soft).PValue(expected);
    ASSERT_GE(p, 0.0);
    ASSERT_LE(p, 1.0);
    for (int k = 0; k < 3; ++k)
      below[k] += p <= alpha[k];
  }
  for (int k = 0; k < 3; ++k)
  {
    const double rate = static_cast<double>(below[k]) / trials;
    const double sd = std::sqrt(alpha[k] * (1 - alpha[k]) / trials);
    EXPECT_LE(rate, alpha[k] + 3 * sd) << alpha[k];
    EXPECT_GE(rate, 0.5 * alpha[k] - 3 * sd) << alpha[k] << ": far too conservative";
  }
}

TEST(SoftAgreement, BitsReadAsZeroDoNotDilute)
{
  // Half the bits strong and agreeing, half near zero with random signs (an
  // averaged collusion): about 2^-32, where the binomial test on all 64
  // bits with ~48 agreeing gives only ~1e-5.
  const std::size_t n = 64;
  KeyedStream rng("test", "soft agreement collusion");
  std::vector<double> soft(n);
  Bits expected(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    expected[i] = rng.NextDouble() < 0.5 ? 1 : 0;
    if (i % 2 == 0)
      soft[i] = expected[i] ? 1.0 : -1.0;
    else
      soft[i] = (rng.NextDouble() < 0.5 ? -1 : 1) * 1e-3 * rng.NextDouble();
  }
  const double p = SoftAgreementTest(soft).PValue(expected);
  EXPECT_LT(p, 1e-9);
  EXPECT_GT(p, 1e-11);
}

TEST(SoftAgreement, CappedWeightsAreTheTestOfTheCappedValues)
{
  // Half the bits agree at the embedding's 1, half are the mesh's own
  // offsets (random signs, up to 8): capped at 1 the offsets no longer
  // outweigh the mark.
  const std::size_t n = 64;
  KeyedStream rng("test", "soft agreement cap");
  std::vector<double> soft(n), capped(n);
  Bits expected(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    expected[i] = rng.NextDouble() < 0.5 ? 1 : 0;
    const double m = i % 2 == 0 ? 1.0 : 8 * rng.NextDouble();
    const bool one = i % 2 == 0 ? expected[i] != 0 : rng.NextDouble() < 0.5;
    soft[i] = one ? m : -m;
    capped[i] = one ? std::min(m, 1.0) : -std::min(m, 1.0);
  }
  const double p = SoftAgreementTest(soft, 1.0).PValue(expected);
  EXPECT_DOUBLE_EQ(p, SoftAgreementTest(capped).PValue(expected));
  EXPECT_LT(p, 1e-4 * SoftAgreementTest(soft).PValue(expected));
  EXPECT_THROW(SoftAgreementTest(soft, 0.0), std::invalid_argument);
  EXPECT_THROW(SoftAgreementTest(soft, std::nan("")), std::invalid_argument);

  // Still conservative under the null (32 bits: capped weights make the
  // exact tail's table large).
  const std::size_t trials = 4000, m = 32;
  soft.resize(m);
  expected.resize(m);
  std::size_t below = 0;
  for (std::size_t t = 0; t < trials; ++t)
  {
    for (std::size_t i = 0; i < m; ++i)
    {
      const double w = std::exp(2 * rng.NextGaussian());
      soft[i] = rng.NextDouble() < 0.5 ? -w : w;
      expected[i] = rng.NextDouble() < 0.5 ? 1 : 0;
    }
    below += SoftAgreementTest(soft, 1.0).PValue(expected) <= 0.05;
  }
  const double rate = static_cast<double>(below) / trials, sd = std::sqrt(0.05 * 0.95 / trials);
  EXPECT_LE(rate, 0.05 + 3 * sd);
  EXPECT_GE(rate, 0.025 - 3 * sd) << "far too conservative";
}
