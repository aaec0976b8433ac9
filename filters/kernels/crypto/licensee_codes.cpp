// SPDX-License-Identifier: GPL-3.0-or-later
#include "crypto/licensee_codes.h"

#include "crypto/detection.h"
#include "crypto/keyed_prf.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace meshmark
{
namespace
{
// At most 2^24 licensees per registry: a trace enumerates the distances
// between the issued codewords (NeighbourAccusationBound).
constexpr unsigned kMaxIndexBits = 24;
constexpr unsigned kMaxEnumerated = kMaxIndexBits;

std::size_t LargestPowerOfTwoAtMost(std::size_t n)
{
  std::size_t p = 1;
  while (p <= n / 2)
    p *= 2;
  return p;
}

unsigned Log2(std::size_t p)
{
  return static_cast<unsigned>(__builtin_ctzll(p));
}

// Parity of the bits of v.
std::uint8_t Parity(std::size_t v)
{
  return static_cast<std::uint8_t>(__builtin_popcountll(v) & 1);
}

// GF(2^m) by exponent and logarithm tables over a primitive polynomial.
class Field
{
public:
  explicit Field(unsigned m)
    : N((1u << m) - 1)
    , Exp(2 * static_cast<std::size_t>(N))
    , Log(static_cast<std::size_t>(N) + 1)
    , Trace(static_cast<std::size_t>(N) + 1)
  {
    // Primitive polynomials, bit m set (m = 2..12).
    static constexpr std::uint32_t kPoly[] = {
      0, 0, 0x7, 0xB, 0x13, 0x25, 0x43, 0x89, 0x11D, 0x211, 0x409, 0x805, 0x1053
    };
    std::uint32_t x = 1;
    for (std::uint32_t i = 0; i < N; ++i)
    {
      Exp[i] = Exp[i + N] = x;
      Log[x] = i;
      x <<= 1;
      if (x >> m)
        x ^= kPoly[m];
    }
    for (std::uint32_t y = 0; y <= N; ++y)
    {
      std::uint32_t t = y, s = y;
      for (unsigned i = 1; i < m; ++i)
        t ^= (s = Mul(s, s));
      Trace[y] = static_cast<std::uint8_t>(t); // 0 or 1: the trace lies in GF(2)
    }
  }
  std::uint32_t Mul(std::uint32_t a, std::uint32_t b) const
  {
    return a == 0 || b == 0 ? 0 : Exp[Log[a] + Log[b]];
  }
  std::uint32_t Alpha(std::uint32_t i) const { return Exp[i % N]; }
  // x^e for e in [1, N).
  std::uint32_t Pow(std::uint32_t x, std::uint32_t e) const
  {
    return x == 0 ? 0 : Exp[static_cast<std::uint64_t>(Log[x]) * e % N];
  }
  std::uint8_t Tr(std::uint32_t y) const { return Trace[y]; }
  std::uint32_t N;

private:
  std::vector<std::uint32_t> Exp, Log;
  std::vector<std::uint8_t> Trace;
};

using Row = std::vector<std::uint64_t>; // one bit per position x

// The largest block's code: one row per index bit, and the distance each
// prefix of rows guarantees.
struct BlockCode
{
  std::size_t length = 0;
  std::vector<Row> rows;
  std::vector<std::size_t> bound; // bound[r]: distance for indices below 2^r
};

// Keeps rows linearly independent (incremental echelon form).
class Basis
{
public:
  bool Add(Row v)
  {
    for (const auto& [pivot, r] : Rows)
      if ((v[pivot / 64] >> (pivot % 64)) & 1u)
        for (std::size_t w = 0; w < v.size(); ++w)
          v[w] ^= r[w];
    for (std::size_t w = 0; w < v.size(); ++w)
      if (v[w] != 0)
      {
        Rows.emplace_back(w * 64 + static_cast<std::size_t>(__builtin_ctzll(v[w])), std::move(v));
        return true;
      }
    return false;
  }

private:
  std::vector<std::pair<std::size_t, Row>> Rows;
};

// Cyclotomic coset leaders of GF(2^m)'s exponents mod n (0 excluded),
// largest first, with their coset sizes.
std::vector<std::pair<std::uint32_t, unsigned>> CosetLeaders(std::uint32_t n)
{
  std::vector<std::pair<std::uint32_t, unsigned>> leaders;
  std::vector<bool> seen(n, false);
  for (std::uint32_t j = 1; j < n; ++j)
  {
    if (seen[j])
      continue;
    unsigned size = 0;
    for (std::uint32_t t = j; !seen[t]; t = static_cast<std::uint32_t>(2ull * t % n))
    {
      seen[t] = true;
      ++size;
    }
    leaders.emplace_back(j, size);
  }
  std::reverse(leaders.begin(), leaders.end());
  return leaders;
}

BlockCode MakeBlockCode(unsigned m)
{
  BlockCode c;
  c.length = std::size_t{ 1 } << m;
  const std::size_t words = (c.length + 63) / 64;
  const std::size_t half = c.length / 2;
  Basis basis;
  auto add = [&](Row r)
  {
    if (basis.Add(r))
      c.rows.push_back(std::move(r));
    return c.rows.size();
  };
  c.bound.push_back(c.length); // one licensee
  // The linear functions <u, x>: bit k of x.
  for (unsigned k = 0; k < m; ++k)
  {
    Row r(words, 0);
    for (std::size_t x = 0; x < c.length; ++x)
      if ((x >> k) & 1u)
        r[x / 64] |= std::uint64_t{ 1 } << (x % 64);
    add(std::move(r));
    c.bound.push_back(half);
  }
  if (m < 2)
    return c;
  const Field f(m);
  for (const auto& [j, size] : CosetLeaders(f.N))
  {
    if (j == half - 1) // the linear functions' coset, added above
      continue;
    // Cosets while the bound stays at 3/8 of the block, and, from 64 bits
    // on, until 2^16 licensees are numbered.
    const bool far = 8 * (static_cast<std::size_t>(j) + 1) >= 3 * c.length;
    if ((!far && (m < 6 || c.rows.size() >= 16)) || c.rows.size() >= kMaxIndexBits)
      break;
    const std::uint32_t e = f.N - j;
    // |C_j| independent functions Tr(beta x^e), beta = alpha^t.
    for (std::uint32_t t = 0, got = 0; got < size && t < f.N; ++t)
    {
      const std::uint32_t beta = f.Alpha(t);
      Row r(words, 0);
      for (std::size_t x = 1; x < c.length; ++x)
        if (f.Tr(f.Mul(beta, f.Pow(static_cast<std::uint32_t>(x), e))))
          r[x / 64] |= std::uint64_t{ 1 } << (x % 64);
      const std::size_t before = c.rows.size();
      if (add(std::move(r)) > before)
      {
        ++got;
        c.bound.push_back(j + 1);
        if (c.rows.size() >= kMaxIndexBits)
          break;
      }
    }
  }
  return c;
}

const BlockCode& CodeOfLength(std::size_t length)
{
  static std::mutex lock;
  static std::map<std::size_t, std::unique_ptr<BlockCode>> codes;
  std::lock_guard<std::mutex> hold(lock);
  auto& c = codes[length];
  if (!c)
    c = std::make_unique<BlockCode>(MakeBlockCode(Log2(length)));
  return *c;
}

// The blocks of nbits, largest first.
std::vector<std::size_t> Blocks(std::size_t nbits)
{
  std::vector<std::size_t> blocks;
  for (std::size_t left = nbits; left > 0;)
  {
    blocks.push_back(LargestPowerOfTwoAtMost(left));
    left -= blocks.back();
  }
  return blocks;
}

// The unmasked, unpermuted codeword of `index`.
Bits PlainCodeword(std::size_t index, std::size_t nbits)
{
  const auto blocks = Blocks(nbits);
  const BlockCode& code = CodeOfLength(blocks.front());
  Row first(code.rows.front().size(), 0);
  for (std::size_t r = 0; r < code.rows.size(); ++r)
    if ((index >> r) & 1u)
      for (std::size_t w = 0; w < first.size(); ++w)
        first[w] ^= code.rows[r][w];
  Bits plain;
  plain.reserve(nbits);
  for (std::size_t x = 0; x < code.length; ++x)
    plain.push_back(static_cast<std::uint8_t>((first[x / 64] >> (x % 64)) & 1u));
  for (std::size_t b = 1; b < blocks.size(); ++b)
  {
    const std::size_t u = index % blocks[b]; // the linear function's coefficients
    for (std::size_t x = 0; x < blocks[b]; ++x)
      plain.push_back(Parity(u & x));
  }
  return plain;
}

// The key's permutation and mask of the codewords.
struct KeyMask
{
  KeyMask(const std::string& key, std::size_t nbits)
    : Perm(KeyedStream(key, "licensee-codeword-permutation").Permutation(nbits))
    , Mask(KeyedStream(key, "licensee-codeword-mask").Bits(nbits))
  {
  }
  Bits Apply(const Bits& plain) const
  {
    Bits code(plain.size());
    for (std::size_t t = 0; t < plain.size(); ++t)
      code[Perm[t]] = static_cast<std::uint8_t>(plain[t] ^ Mask[Perm[t]]);
    return code;
  }
  std::vector<std::size_t> Perm;
  Bits Mask;
};

// Index bits needed to number `licensees` licensees.
unsigned IndexBits(std::size_t licensees)
{
  unsigned b = 0;
  while (b < 63 && (std::size_t{ 1 } << b) < licensees)
    ++b;
  return b;
}
} // namespace

std::size_t MaxLicensees(std::size_t nbits)
{
  if (nbits == 0)
    throw std::invalid_argument("a codeword needs at least one bit");
  return std::size_t{ 1 } << CodeOfLength(LargestPowerOfTwoAtMost(nbits)).rows.size();
}

std::vector<Bits> LicenseeCodewords(const std::string& key,
  std::size_t licensees,
  std::size_t nbits)
{
  if (licensees > MaxLicensees(nbits))
    throw std::invalid_argument(std::to_string(nbits) + " payload bits give codewords to at most " +
                                std::to_string(MaxLicensees(nbits)) + " licensees, not " +
                                std::to_string(licensees) + " (use more bits)");
  const KeyMask km(key, nbits);
  std::vector<Bits> codes;
  codes.reserve(licensees);
  for (std::size_t i = 0; i < licensees; ++i)
    codes.push_back(km.Apply(PlainCodeword(i, nbits)));
  return codes;
}

Bits LicenseeCodeword(const std::string& key, std::size_t index, std::size_t nbits)
{
  if (index >= MaxLicensees(nbits))
    throw std::invalid_argument(std::to_string(nbits) + " payload bits give codewords to at most " +
                                std::to_string(MaxLicensees(nbits)) + " licensees, not " +
                                std::to_string(index + 1) + " (use more bits)");
  return KeyMask(key, nbits).Apply(PlainCodeword(index, nbits));
}

std::size_t GuaranteedDistance(std::size_t licensees, std::size_t nbits)
{
  if (licensees > MaxLicensees(nbits))
    throw std::invalid_argument("more licensees than the code numbers");
  if (licensees < 2)
    return nbits;
  const auto blocks = Blocks(nbits);
  const unsigned b = IndexBits(licensees);
  std::size_t d = CodeOfLength(blocks.front()).bound[b];
  // A smaller block separates every pair when all the indices' XORs stay
  // below its size.
  for (std::size_t k = 1; k < blocks.size(); ++k)
    if ((std::size_t{ 1 } << b) <= blocks[k])
      d += blocks[k] / 2;
  return d;
}

std::size_t MinimumDistance(const std::string& key, std::size_t licensees, std::size_t nbits)
{
  (void)key; // the mask cancels and the permutation keeps weights
  if (licensees > MaxLicensees(nbits))
    throw std::invalid_argument("more licensees than the code numbers");
  if (licensees < 2)
    return nbits;
  const std::vector<double> counts = DistanceCounts(licensees, nbits);
  for (std::size_t w = 1; w <= nbits; ++w)
    if (counts[w] > 0)
      return w;
  return nbits;
}

bool BeyondReedMuller(std::size_t licensees, std::size_t nbits)
{
  return licensees > LargestPowerOfTwoAtMost(nbits);
}

std::vector<double> DistanceCounts(std::size_t licensees, std::size_t nbits)
{
  if (licensees > MaxLicensees(nbits))
    throw std::invalid_argument("more licensees than the code numbers");
  std::vector<double> counts(nbits + 1, 0.0);
  if (licensees < 2)
    return counts;
  const unsigned b = IndexBits(licensees);
  if (b > kMaxEnumerated)
    throw std::invalid_argument("distance counts of more than 2^24 licensees are not enumerated");
  // Every nonzero XOR d < 2^b of two indices below `licensees` occurs
  // (2^(b-1) < licensees: d = i XOR j with i = 0 or i = 2^(b-1)); walk them
  // in Gray-code order, one row per step.
  const auto blocks = Blocks(nbits);
  const BlockCode& code = CodeOfLength(blocks.front());
  Row word(code.rows.front().size(), 0);
  for (std::size_t g = 1; g < (std::size_t{ 1 } << b); ++g)
  {
    const unsigned r = static_cast<unsigned>(__builtin_ctzll(g));
    for (std::size_t w = 0; w < word.size(); ++w)
      word[w] ^= code.rows[r][w];
    const std::size_t d = g ^ (g >> 1);
    std::size_t weight = 0;
    for (const auto w : word)
      weight += static_cast<std::size_t>(__builtin_popcountll(w));
    for (std::size_t k = 1; k < blocks.size(); ++k)
      weight += (d % blocks[k]) != 0 ? blocks[k] / 2 : 0;
    counts[weight] += 1;
  }
  return counts;
}

namespace
{
// P[X >= t] for X hypergeometric: w draws from n positions of which e are
// errors; lf[i] = log i!.
double HypergeometricUpperTail(const std::vector<double>& lf,
  std::size_t n,
  std::size_t e,
  std::size_t w,
  std::size_t t)
{
  const std::size_t lo = e + w > n ? e + w - n : 0, hi = std::min(e, w);
  if (t <= lo)
    return 1.0;
  if (t > hi)
    return 0.0;
  auto choose = [&](std::size_t a, std::size_t b) { return lf[a] - lf[b] - lf[a - b]; };
  const double all = choose(n, w);
  double p = 0;
  for (std::size_t x = t; x <= hi; ++x)
    p += std::exp(choose(e, x) + choose(n - e, w - x) - all);
  return std::min(1.0, p);
}
} // namespace

double NeighbourAccusationBound(const std::vector<double>& counts,
  std::size_t n,
  std::size_t agreeing)
{
  if (counts.size() != n + 1 || agreeing > n)
    throw std::invalid_argument("distance counts of another length");
  std::vector<double> lf(n + 1, 0.0);
  for (std::size_t i = 1; i <= n; ++i)
    lf[i] = lf[i - 1] + std::log(static_cast<double>(i));
  double bound = 0;
  for (std::size_t w = 1; w <= n; ++w)
  {
    if (counts[w] == 0)
      continue;
    // With e errors against the guilty codeword, of which x fall where the
    // innocent differs from it, the innocent disagrees with the reading in
    // (e - x) + (w - x) bits: it agrees in `agreeing` or more when
    // 2x >= e + w - (n - agreeing).
    double worst = 0;
    for (std::size_t e = 0; e <= n && worst < 1; ++e)
    {
      const std::size_t slack = n - agreeing;
      const std::size_t t = e + w > slack ? (e + w - slack + 1) / 2 : 0;
      worst = std::max(worst, HypergeometricUpperTail(lf, n, e, w, t));
    }
    bound += counts[w] * worst;
    if (bound >= 1)
      return 1.0;
  }
  return bound;
}

double HardAccusationBound(const std::vector<double>* neighbours,
  std::size_t n,
  std::size_t agreeing,
  double hypotheses,
  double readings)
{
  double b = hypotheses * std::exp(LogBinomialUpperTail(n, agreeing));
  if (neighbours && b < 1)
    b += readings * NeighbourAccusationBound(*neighbours, n, agreeing);
  return std::min(1.0, b);
}
} // namespace meshmark
