// SPDX-License-Identifier: GPL-3.0-or-later
#include "crypto/detection.h"

#include "crypto/keyed_prf.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace meshmark
{
namespace
{
double LogChoose(std::size_t n, std::size_t k)
{
  return std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(k) + 1) -
         std::lgamma(static_cast<double>(n - k) + 1);
}

// log(sum exp(v)) without overflow.
double LogSumExp(const std::vector<double>& v)
{
  double m = -INFINITY;
  for (double x : v)
    m = std::max(m, x);
  if (!std::isfinite(m))
    return m;
  double s = 0;
  for (double x : v)
    s += std::exp(x - m);
  return m + std::log(s);
}

// Our embedding of the payload, before whitening (what the de-whitened
// bits read should equal).
Bits EmbeddedCodeword(const Bits& payload, std::size_t n, bool ecc)
{
  if (!ecc)
    return payload;
  Bits withCrc = payload;
  const std::uint16_t crc = Crc16(payload);
  for (int b = 15; b >= 0; --b)
    withCrc.push_back(static_cast<std::uint8_t>((crc >> b) & 1));
  Bits coded = ConvolutionalEncode(withCrc);
  coded.resize(n, 0);
  return coded;
}

std::size_t Agreeing(const Bits& a, const Bits& b)
{
  std::size_t k = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    k += a[i] == b[i];
  return k;
}
} // namespace

double LogBinomialUpperTail(std::size_t n, std::size_t k)
{
  if (k == 0)
    return 0;
  if (k > n)
    return -INFINITY;
  std::vector<double> terms;
  for (std::size_t j = k; j <= n; ++j)
    terms.push_back(LogChoose(n, j));
  return LogSumExp(terms) - static_cast<double>(n) * std::log(2.0);
}

Detection Detect(const std::string& key,
  const ExtractedPayload& got,
  const std::string& expected_hex,
  bool ecc,
  double false_alarm)
{
  if (!(false_alarm > 0 && false_alarm < 1))
    throw std::invalid_argument("the false-alarm probability must be in (0, 1)");
  Detection d;
  d.false_alarm = false_alarm;
  const std::size_t n = got.bits.size();
  d.bits = n;
  if (!expected_hex.empty())
  {
    d.test = "expected-payload";
    const Bits payload = ParseHexBits(expected_hex, ecc ? EccPayloadBits(n) : n);
    const Bits codeword = EmbeddedCodeword(payload, n, ecc);
    const std::size_t k = Agreeing(codeword, got.bits);
    d.agree = k;
    // Randomised p-value: P[K > k] + U P[K = k], U from a keyed hash of
    // the bits read and of the claimed codeword (deterministic, independent
    // of K under the null). With the codeword in the hash, one reading
    // tested against many claimed payloads draws a fresh U for each, so the
    // p-value stays uniform given the copy, not only over copies.
    KeyedStream tie(
      key, "detection-tiebreak:" + BitsToString(got.bits) + ":" + BitsToString(codeword));
    const double u = tie.NextDouble();
    const double above = k + 1 <= n ? std::exp(LogBinomialUpperTail(n, k + 1)) : 0.0;
    const double at = std::exp(LogChoose(n, k) - static_cast<double>(n) * std::log(2.0));
    d.p_value = std::min(1.0, above + u * at);
  }
  else if (ecc)
  {
    d.test = "error-correction";
    const std::size_t p = EccPayloadBits(n);
    const std::size_t k = Agreeing(EmbeddedCodeword(got.payload, n, true), got.bits);
    d.agree = k;
    if (got.decoded_ok)
    {
      // P[Bin(n, 1/2) <= n - k] = P[Bin(n, 1/2) >= k].
      const double logp = static_cast<double>(p) * std::log(2.0) + LogBinomialUpperTail(n, k);
      d.p_value = std::min(1.0, std::exp(logp));
    }
  }
  d.detected = d.p_value <= false_alarm;
  return d;
}
Bits ExpectedRawBits(const std::string& expected_hex, std::size_t n, bool ecc)
{
  return EmbeddedCodeword(ParseHexBits(expected_hex, ecc ? EccPayloadBits(n) : n), n, ecc);
}

SoftAgreementTest::SoftAgreementTest(const std::vector<double>& soft, double cap)
  : Soft(soft)
{
  if (!(cap > 0))
    throw std::invalid_argument("the weights' cap must be positive");
  constexpr long kLevels = 512;
  double wmax = 0;
  for (double v : soft)
  {
    const double w = std::isfinite(v) ? std::min(std::abs(v), cap) : 0.0;
    Weight.push_back(w);
    wmax = std::max(wmax, w);
  }
  long total = 0;
  if (wmax > 0)
  {
    Unit = wmax / kLevels;
    for (double w : Weight)
    {
      const long q = std::lround(w / Unit);
      Level.push_back(q);
      RoundingError += std::abs(w - static_cast<double>(q) * Unit);
      total += q;
    }
  }
  // Distribution of T_q = sum e_i q_i over [-total, total], then its upper tail.
  Offset = total;
  std::vector<double> pmf(static_cast<std::size_t>(2 * total + 1), 0.0), next(pmf.size());
  pmf[static_cast<std::size_t>(Offset)] = 1;
  long reach = 0; // current support [-reach, reach]
  for (long q : Level)
  {
    if (q == 0)
      continue;
    std::fill(next.begin(), next.end(), 0.0);
    for (long v = -reach; v <= reach; ++v)
    {
      const double p = pmf[static_cast<std::size_t>(v + Offset)];
      if (p == 0)
        continue;
      next[static_cast<std::size_t>(v + q + Offset)] += 0.5 * p;
      next[static_cast<std::size_t>(v - q + Offset)] += 0.5 * p;
    }
    reach += q;
    pmf.swap(next);
  }
  Tail.assign(pmf.size() + 1, 0.0);
  for (long i = static_cast<long>(pmf.size()) - 1; i >= 0; --i)
    Tail[static_cast<std::size_t>(i)] =
      std::min(1.0, Tail[static_cast<std::size_t>(i + 1)] + pmf[static_cast<std::size_t>(i)]);
}

double SoftAgreementTest::Score(const Bits& expected) const
{
  if (expected.size() != Soft.size())
    throw std::invalid_argument("the expected bits and the soft values differ in number");
  double t = 0;
  for (std::size_t i = 0; i < Soft.size(); ++i)
  {
    const bool one = Soft[i] > 0;
    t += (one == (expected[i] != 0) ? 1.0 : -1.0) * Weight[i];
  }
  return t;
}

double SoftAgreementTest::PValue(const Bits& expected) const
{
  const double t = Score(expected);
  if (Unit <= 0)
    return 1;
  // T >= t implies T_q * unit >= t - RoundingError.
  const double v = std::ceil((t - RoundingError) / Unit - 1e-9);
  const long index = static_cast<long>(std::max(-static_cast<double>(Offset), v)) + Offset;
  if (index > 2 * Offset)
    return 0;
  return Tail[static_cast<std::size_t>(std::max(0L, index))];
}
} // namespace meshmark
