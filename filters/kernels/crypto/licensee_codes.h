// SPDX-License-Identifier: GPL-3.0-or-later
// Licensee codewords: the payload each licensee's copy carries, so that a
// leaked copy can be traced to its licensee.
//
// Construction (N payload bits, licensee index i):
//   N is split into the powers of two of its binary expansion,
//   N = 2^k0 + 2^k1 + ... (k0 > k1 > ...). Block j holds the first-order
//   Reed-Muller codeword of index i mod 2^kj without its complement, the
//   linear function x -> <u, x> over GF(2)^kj with u = i mod 2^kj. The
//   concatenation is permuted and XORed with a mask, both derived from the
//   key ("licensee-codeword-permutation", "licensee-codeword-mask").
//
// Two distinct linear functions differ in exactly half of their inputs,
// so for N a power of two and L <= N licensees every pair of codewords is
// exactly N/2 bits apart (the Plotkin bound: no binary code of L > 2
// codewords has a larger minimum distance), and their +-1 forms are
// orthogonal: an innocent licensee's score against a guilty one's copy is
// zero. Without the key, the mask makes every codeword look like fair
// coins. For other N, blocks smaller than L repeat indices; MinimumDistance
// reports what is reached.
#pragma once

#include "crypto/payload_codec.h"

#include <cstddef>
#include <string>

namespace meshmark
{
/// The largest number of licensees N payload bits serve: 2^floor(log2 N)
/// (the largest block's distinct codewords). N >= 1.
std::size_t MaxLicensees(std::size_t nbits);

/// Licensee `index`'s codeword of `nbits` bits under `key`. Throws
/// std::invalid_argument for nbits == 0 or index >= MaxLicensees(nbits).
Bits LicenseeCodeword(const std::string& key, std::size_t index, std::size_t nbits);

/// The smallest Hamming distance between the codewords of licensees
/// 0..licensees-1 (nbits when licensees < 2).
std::size_t MinimumDistance(const std::string& key, std::size_t licensees, std::size_t nbits);
} // namespace meshmark
