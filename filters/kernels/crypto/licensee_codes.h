// SPDX-License-Identifier: GPL-3.0-or-later
// Licensee codewords: the payload each licensee's copy carries, so that a
// leaked copy can be traced to its licensee.
//
// Construction (N payload bits, licensee index i):
//   N is split into the powers of two of its binary expansion,
//   N = 2^m + 2^k1 + ... (m > k1 > ...). The largest block, of 2^m bits,
//   holds a codeword of a nested extended BCH code of length 2^m, one
//   position per element x of GF(2^m) (x's bits in the polynomial basis):
//     c(x) = <u, x>  +  b  +  sum_j Tr(a_j x^(n - j)),    n = 2^m - 1,
//   where the index's bits give, in this order, u (m bits: the linear
//   function of the first-order Reed-Muller code without its complement),
//   b (the complement, 1 bit) and the coefficients a_j of the cyclotomic
//   cosets of GF(2^m)'s exponents in decreasing order of their leaders j
//   (|C_j| bits each). The smaller blocks hold <i mod 2^kj, x> as before.
//   The concatenation is permuted and XORed with a mask, both derived from
//   the key ("licensee-codeword-permutation", "licensee-codeword-mask").
//
// Distances (the code is linear in the index, so any two codewords i, j
// differ where codeword i XOR j of the unmasked code is 1):
//   - up to 2^m licensees (the indices of the code before the extension):
//     exactly N/2 apart for N a power of two, orthogonal in +-1 form;
//     these codewords are unchanged, so a registry keeps its codewords;
//   - up to 2^(m+1): at least 2^(m-1) (first-order Reed-Muller);
//   - beyond, with the cosets of leaders >= j: at least j + 1 (the BCH
//     bound: the code's zeros include 1..j-1; extended, the weight is
//     even). Cosets are added while j + 1 >= 3/8 of the block: at 64 bits
//     the [64, 16, 24] extended BCH code, 65,536 licensees at distance 24;
//     at 128 bits [128, 22, 48]; at 32 bits [32, 11, 12].
// Without the key, the mask makes every codeword look like fair coins.
#pragma once

#include "crypto/payload_codec.h"

#include <cstddef>
#include <string>

namespace meshmark
{
/// The code's name, for reports and registries.
inline constexpr const char* kLicenseeCodeName = "nested-ebch-1";

/// The largest number of licensees N payload bits serve: 2^k for the
/// dimension k of the largest block's code, at most 2^24 (a trace
/// enumerates the issued codewords' distances). N >= 1.
std::size_t MaxLicensees(std::size_t nbits);

/// Licensee `index`'s codeword of `nbits` bits under `key`. Throws
/// std::invalid_argument for nbits == 0 or index >= MaxLicensees(nbits).
Bits LicenseeCodeword(const std::string& key, std::size_t index, std::size_t nbits);

/// The codewords of licensees 0..licensees-1 (each LicenseeCodeword's),
/// with the key's permutation and mask derived once.
std::vector<Bits> LicenseeCodewords(const std::string& key,
  std::size_t licensees,
  std::size_t nbits);

/// The smallest Hamming distance between the codewords of licensees
/// 0..licensees-1 (nbits when licensees < 2), measured: by the code's
/// linearity, codewords i and j differ as codewords i XOR j and 0 do, and
/// every such XOR below the next power of two occurs, so the minimum over
/// those is exact. `key` does not change distances.
std::size_t MinimumDistance(const std::string& key, std::size_t licensees, std::size_t nbits);

/// The distance the construction guarantees for that many licensees
/// (the bounds above, summed over the blocks).
std::size_t GuaranteedDistance(std::size_t licensees, std::size_t nbits);

/// Whether licensees 0..licensees-1 go beyond the first-order Reed-Muller
/// codewords without complement (more licensees than the largest block has
/// bits): then some pairs are closer than half the bits, and an innocent's
/// agreement with a guilty licensee's copy is no longer that of fair coins.
bool BeyondReedMuller(std::size_t licensees, std::size_t nbits);

/// counts[w], w = 0..nbits: how many indices d in [1, 2^b) (b the index
/// bits of `licensees`) give codewords d and 0 at distance w: for any
/// issued codeword, at least as many issued codewords lie at distance w.
std::vector<double> DistanceCounts(std::size_t licensees, std::size_t nbits);

/// The probability that some innocent licensee's codeword agrees with a
/// reading in `agreeing` of its n bits or more, when the suspect carries
/// one guilty licensee's codeword, read with errors wherever (any number),
/// but at positions that do not depend on the key's permutation: for an
/// innocent at distance w from the guilty one, the w positions where they
/// differ are a uniformly random w-subset given the errors, and it agrees
/// in `agreeing` bits only if enough errors fall there (hypergeometric).
/// Summed over counts[w] (a union bound), the worst number of errors for
/// each w. counts: from DistanceCounts, or raw-bit distances.
double NeighbourAccusationBound(const std::vector<double>& counts,
  std::size_t n,
  std::size_t agreeing);

/// The bound a trace accuses on by hard agreement: `hypotheses` x
/// P[Binomial(n, 1/2) >= agreeing] (a copy of nobody's, or read with
/// another key) plus, when `neighbours` is given (codes beyond
/// Reed-Muller), `readings` x NeighbourAccusationBound (a guilty
/// licensee's copy whose near codewords are innocents'). At most 1.
double HardAccusationBound(const std::vector<double>* neighbours,
  std::size_t n,
  std::size_t agreeing,
  double hypotheses,
  double readings);
} // namespace meshmark
