// SPDX-License-Identifier: GPL-3.0-or-later
#include "crypto/licensee_codes.h"

#include "crypto/keyed_prf.h"

#include <stdexcept>

namespace meshmark
{
namespace
{
std::size_t LargestPowerOfTwoAtMost(std::size_t n)
{
  std::size_t p = 1;
  while (p <= n / 2)
    p *= 2;
  return p;
}

// Parity of the bits of v.
std::uint8_t Parity(std::size_t v)
{
  std::uint8_t p = 0;
  for (; v != 0; v &= v - 1)
    p ^= 1u;
  return p;
}
} // namespace

std::size_t MaxLicensees(std::size_t nbits)
{
  if (nbits == 0)
    throw std::invalid_argument("a codeword needs at least one bit");
  return LargestPowerOfTwoAtMost(nbits);
}

Bits LicenseeCodeword(const std::string& key, std::size_t index, std::size_t nbits)
{
  if (index >= MaxLicensees(nbits))
    throw std::invalid_argument(std::to_string(nbits) + " payload bits give codewords to at most " +
                                std::to_string(MaxLicensees(nbits)) + " licensees, not " +
                                std::to_string(index + 1) + " (use more bits)");
  // Blocks of the binary expansion of nbits, largest first.
  Bits plain;
  plain.reserve(nbits);
  std::size_t left = nbits;
  while (left > 0)
  {
    const std::size_t block = LargestPowerOfTwoAtMost(left);
    const std::size_t u = index % block; // the linear function's coefficients
    for (std::size_t x = 0; x < block; ++x)
      plain.push_back(Parity(u & x));
    left -= block;
  }
  const std::vector<std::size_t> perm =
    KeyedStream(key, "licensee-codeword-permutation").Permutation(nbits);
  const Bits mask = KeyedStream(key, "licensee-codeword-mask").Bits(nbits);
  Bits code(nbits);
  for (std::size_t t = 0; t < nbits; ++t)
    code[perm[t]] = static_cast<std::uint8_t>(plain[t] ^ mask[perm[t]]);
  return code;
}

std::size_t MinimumDistance(const std::string& key, std::size_t licensees, std::size_t nbits)
{
  std::vector<Bits> codes;
  for (std::size_t i = 0; i < licensees; ++i)
    codes.push_back(LicenseeCodeword(key, i, nbits));
  std::size_t best = nbits;
  for (std::size_t a = 0; a < codes.size(); ++a)
    for (std::size_t b = a + 1; b < codes.size(); ++b)
    {
      std::size_t d = 0;
      for (std::size_t t = 0; t < nbits; ++t)
        d += codes[a][t] != codes[b][t];
      if (d < best)
        best = d;
    }
  return best;
}
} // namespace meshmark
