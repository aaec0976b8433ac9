// SPDX-License-Identifier: GPL-3.0-or-later
// Payload and key parsing: hex and text payloads, the error-correcting
// decoder on arbitrary soft values, and the detection decision.
#include "crypto/detection.h"
#include "crypto/payload_codec.h"
#include "fuzz_common.h"

#include <cctype>
#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 2)
    return 0;
  const std::size_t nbits = 1 + data[0] % 200;
  const std::string text = meshmark_fuzz::Bytes(data + 1, size - 1);
  try
  {
    const meshmark::Bits b = meshmark::ParseHexBits(text, nbits);
    std::string lower = text;
    for (char& ch : lower)
      ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (lower.size() > 2 && lower[0] == '0' && lower[1] == 'x') // the accepted prefix
      lower = lower.substr(2);
    if (b.size() != nbits || meshmark::BitsToHex(b) != lower)
      std::abort();
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  try
  {
    const meshmark::Bits b = meshmark::MessageToBits(text, nbits);
    if (b.size() != nbits)
      std::abort();
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  // The bytes as soft values (any double, NaN and Inf included) of 172
  // raw bits with error correction, then the decision with and without an
  // expected payload; the text is the key.
  std::vector<double> soft(172, 0.0);
  for (std::size_t i = 0; i < soft.size() && 8 * (i + 1) <= size - 1; ++i)
    std::memcpy(&soft[i], data + 1 + 8 * i, 8);
  try
  {
    const meshmark::ExtractedPayload p = meshmark::InterpretSoftBits(text, soft, true);
    const meshmark::Detection d = meshmark::Detect(text, p, "", true, 1e-6);
    if (!(d.p_value >= 0 && d.p_value <= 1))
      std::abort();
    const meshmark::Detection e =
      meshmark::Detect(text, p, meshmark::BitsToHex(p.payload), true, 1e-6);
    if (!(e.p_value >= 0 && e.p_value <= 1))
      std::abort();
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
