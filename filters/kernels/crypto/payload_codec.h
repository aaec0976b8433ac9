// SPDX-License-Identifier: GPL-3.0-or-later
// Payload bits: parsing from hex or text, formatting, key whitening, and the
// optional error-correcting layer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace meshmark
{
using Bits = std::vector<std::uint8_t>; // one bit (0/1) per element, first bit first

/// Hex to exactly nbits bits, most significant bit of the first digit first.
/// The hex string must have ceil(nbits/4) digits, and the unused low bits of
/// the last digit must be zero. Throws std::invalid_argument with a reason.
Bits ParseHexBits(const std::string& hex, std::size_t nbits);

/// Bits to hex (ceil(n/4) lowercase digits, unused low bits zero).
std::string BitsToHex(const Bits& bits);

/// Text to bits: its UTF-8 bytes, 8 bits each, most significant bit first,
/// then zero bits up to nbits. Throws when the text needs more than nbits.
Bits MessageToBits(const std::string& text, std::size_t nbits);

/// The inverse of MessageToBits, for reading: the bits' bytes as text when
/// they hold one (valid UTF-8 without control characters other than tab
/// and line breaks, then only zero bytes and zero bits); false otherwise,
/// e.g. for a payload given in hex, or one the reading got wrong.
bool BitsToMessage(const Bits& bits, std::string& text);

/// "0101..." string.
std::string BitsToString(const Bits& bits);

/// The key-derived whitening keystream, purpose "payload-whitening".
Bits WhiteningBits(const std::string& key, std::size_t n);

/// bits XOR keystream (applied before embedding and after extraction).
Bits Whiten(const Bits& bits, const std::string& key);

/// Fraction of differing bits (sizes must agree).
double BitErrorRate(const Bits& a, const Bits& b);

/// Correlation of two bit strings mapped to +-1 (1 = identical, 0 = unrelated).
double BitCorrelation(const Bits& a, const Bits& b);

/// Error correction: convolutional code, rate 1/2, constraint length 7
/// (polynomials 0x6d, 0x4f), terminated with 6 zero tail bits, decoded by a
/// soft-decision Viterbi decoder (libfec). n payload bits -> 2(n+6) coded bits.
std::size_t CodedLength(std::size_t payload_bits);
/// n payload bits -> CodedLength(n) = 2(n + 6) coded bits (any n >= 0).
Bits ConvolutionalEncode(const Bits& payload);
/// soft: one value per coded bit, > 0 means 1, |value| = confidence (1 is
/// the embedded strength). Returns the decoded payload bits.
Bits ViterbiDecode(const std::vector<double>& soft, std::size_t payload_bits);
} // namespace meshmark

namespace meshmark
{
/// The error-correcting layer used by every method: payload + CRC-16
/// (CCITT, polynomial 0x1021, initial 0xFFFF), then the rate-1/2 code.
/// `embedded_bits` raw bits carry EccPayloadBits(embedded_bits) payload bits.
std::size_t EccPayloadBits(std::size_t embedded_bits);
/// CRC-16 of a bit string (any length; bits MSB first), as above.
std::uint16_t Crc16(const Bits& bits);

/// The N bits a method embeds: the payload (hex, N bits without error
/// correction, EccPayloadBits(N) with it), optionally encoded (unused tail
/// bits zero), then XORed with the key's whitening stream.
Bits PrepareEmbeddedBits(const std::string& key,
  const std::string& payload_hex,
  std::size_t n,
  bool ecc);

struct ExtractedPayload
{
  Bits bits;                // raw N bits after removing the whitening stream
  std::vector<double> soft; // the same, as soft values (> 0 means 1)
  Bits payload;             // = bits without ECC; the decoded payload with it
  bool decoded_ok = false;  // with ECC: the CRC matched
};

/// Inverse of PrepareEmbeddedBits from a method's per-bit soft values
/// (before removing the whitening stream).
ExtractedPayload InterpretSoftBits(const std::string& key,
  const std::vector<double>& method_soft,
  bool ecc);

/// An extraction against the payload that was embedded.
struct PayloadComparison
{
  double ber = 0;          // raw bits wrong: against the payload (no ECC) or its encoding (ECC)
  double correlation = 0;  // of the raw bits mapped to +-1 (1 identical, 0 unrelated)
  bool payload_ok = false; // the payload read (decoded with ECC) is the expected one
};
/// `expect_hex` holds the payload (N bits, or EccPayloadBits(N) with ECC,
/// N = got.bits.size()). Throws std::invalid_argument when it is malformed.
PayloadComparison CompareWithExpected(const ExtractedPayload& got,
  const std::string& expect_hex,
  bool ecc);
} // namespace meshmark
