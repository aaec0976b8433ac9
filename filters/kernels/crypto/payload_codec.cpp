// SPDX-License-Identifier: GPL-3.0-or-later
#include "crypto/payload_codec.h"

#include "crypto/keyed_prf.h"
#include "formats/text.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

extern "C"
{
#include <fec.h>
}

namespace meshmark
{
Bits ParseHexBits(const std::string& hex, std::size_t nbits)
{
  const std::size_t digits = (nbits + 3) / 4;
  if (nbits == 0)
  {
    throw std::invalid_argument("the number of bits must be positive");
  }
  std::string h = hex;
  if (h.size() > 2 && h[0] == '0' && (h[1] == 'x' || h[1] == 'X'))
  {
    h = h.substr(2);
  }
  if (h.size() != digits)
  {
    throw std::invalid_argument("payload '" + hex + "' has " + std::to_string(h.size()) +
                                " hex digits, but " + std::to_string(nbits) +
                                " bits need exactly " + std::to_string(digits));
  }
  Bits bits;
  bits.reserve(digits * 4);
  for (char c : h)
  {
    int v;
    if (c >= '0' && c <= '9')
      v = c - '0';
    else if (c >= 'a' && c <= 'f')
      v = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F')
      v = c - 'A' + 10;
    else
      throw std::invalid_argument(
        "payload '" + hex + "' is not hexadecimal (character '" + std::string(1, c) + "')");
    for (int b = 3; b >= 0; --b)
    {
      bits.push_back(static_cast<std::uint8_t>((v >> b) & 1));
    }
  }
  for (std::size_t i = nbits; i < bits.size(); ++i)
  {
    if (bits[i])
    {
      throw std::invalid_argument(
        "payload '" + hex + "': the unused low " + std::to_string(bits.size() - nbits) +
        " bit(s) of the last digit must be zero for " + std::to_string(nbits) + " bits");
    }
  }
  bits.resize(nbits);
  return bits;
}

std::string BitsToHex(const Bits& bits)
{
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < bits.size(); i += 4)
  {
    int v = 0;
    for (std::size_t j = 0; j < 4; ++j)
    {
      v = (v << 1) | (i + j < bits.size() ? (bits[i + j] & 1) : 0);
    }
    out.push_back(digits[v]);
  }
  return out;
}

Bits MessageToBits(const std::string& text, std::size_t nbits)
{
  if (text.size() * 8 > nbits)
  {
    throw std::invalid_argument("message of " + std::to_string(text.size()) + " bytes needs " +
                                std::to_string(text.size() * 8) + " bits, more than the " +
                                std::to_string(nbits) + " available");
  }
  Bits bits(nbits, 0);
  for (std::size_t i = 0; i < text.size(); ++i)
  {
    const auto byte = static_cast<unsigned char>(text[i]);
    for (int b = 0; b < 8; ++b)
    {
      bits[8 * i + b] = static_cast<std::uint8_t>((byte >> (7 - b)) & 1);
    }
  }
  return bits;
}

bool BitsToMessage(const Bits& bits, std::string& text)
{
  std::string bytes;
  const std::size_t whole = bits.size() / 8;
  for (std::size_t i = 0; i < whole; ++i)
  {
    unsigned byte = 0;
    for (int b = 0; b < 8; ++b)
      byte = (byte << 1) | (bits[8 * i + static_cast<std::size_t>(b)] & 1u);
    bytes.push_back(static_cast<char>(byte));
  }
  for (std::size_t i = 8 * whole; i < bits.size(); ++i)
    if (bits[i])
      return false;
  while (!bytes.empty() && bytes.back() == '\0')
    bytes.pop_back();
  if (bytes.empty())
    return false;
  // UTF-8 (text.h), without control characters but tab and line breaks
  // (C1 controls included).
  for (std::size_t i = 0; i < bytes.size();)
  {
    const Utf8Char u = DecodeUtf8(bytes, i);
    const std::uint32_t cp = u.code_point;
    if (u.length == 0 || (cp < 0x20 && cp != '\t' && cp != '\n' && cp != '\r') || cp == 0x7f ||
        (cp >= 0x80 && cp < 0xa0))
      return false;
    i += u.length;
  }
  text = bytes;
  return true;
}

std::string BitsToString(const Bits& bits)
{
  std::string s;
  s.reserve(bits.size());
  for (auto b : bits)
  {
    s.push_back(b ? '1' : '0');
  }
  return s;
}

Bits WhiteningBits(const std::string& key, std::size_t n)
{
  return KeyedStream(key, "payload-whitening").Bits(n);
}

Bits Whiten(const Bits& bits, const std::string& key)
{
  Bits w = WhiteningBits(key, bits.size());
  for (std::size_t i = 0; i < bits.size(); ++i)
  {
    w[i] ^= bits[i];
  }
  return w;
}

double BitErrorRate(const Bits& a, const Bits& b)
{
  if (a.size() != b.size() || a.empty())
  {
    throw std::invalid_argument("bit strings of different or zero length");
  }
  std::size_t d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    d += (a[i] != b[i]);
  }
  return static_cast<double>(d) / static_cast<double>(a.size());
}

double BitCorrelation(const Bits& a, const Bits& b)
{
  return 1.0 - 2.0 * BitErrorRate(a, b);
}

namespace
{
constexpr int kTail = 6;
int Parity(unsigned v)
{
  return __builtin_parity(v);
}
} // namespace

std::size_t CodedLength(std::size_t payload_bits)
{
  return 2 * (payload_bits + kTail);
}

Bits ConvolutionalEncode(const Bits& payload)
{
  Bits out;
  out.reserve(CodedLength(payload.size()));
  unsigned state = 0;
  auto push = [&](unsigned bit)
  {
    state = ((state << 1) | bit) & 0x7f;
    out.push_back(static_cast<std::uint8_t>(Parity(state & V27POLYA)));
    out.push_back(static_cast<std::uint8_t>(Parity(state & V27POLYB)));
  };
  for (auto b : payload)
  {
    push(b & 1u);
  }
  for (int i = 0; i < kTail; ++i)
  {
    push(0);
  }
  return out;
}

Bits ViterbiDecode(const std::vector<double>& soft, std::size_t payload_bits)
{
  const std::size_t coded = CodedLength(payload_bits);
  if (soft.size() < coded)
  {
    throw std::invalid_argument("too few soft values for the code");
  }
  // libfec's soft symbols: 0 = certain 0, 255 = certain 1, 128 = erasure.
  std::vector<unsigned char> sym(coded);
  for (std::size_t i = 0; i < coded; ++i)
  {
    const double s = std::isfinite(soft[i]) ? soft[i] : 0.0;
    sym[i] = static_cast<unsigned char>(std::clamp(std::lround(127.5 + 100.0 * s), 0L, 255L));
  }
  std::unique_ptr<void, void (*)(void*)> dec(
    create_viterbi27(static_cast<int>(payload_bits + kTail)), delete_viterbi27);
  if (!dec)
  {
    throw std::runtime_error("libfec: cannot create a Viterbi decoder");
  }
  init_viterbi27(dec.get(), 0);
  update_viterbi27_blk(dec.get(), sym.data(), static_cast<int>(payload_bits + kTail));
  std::vector<unsigned char> packed((payload_bits + 7) / 8 + 1, 0);
  chainback_viterbi27(dec.get(), packed.data(), static_cast<unsigned>(payload_bits), 0);
  Bits out(payload_bits);
  for (std::size_t i = 0; i < payload_bits; ++i)
  {
    out[i] = static_cast<std::uint8_t>((packed[i / 8] >> (7 - i % 8)) & 1);
  }
  return out;
}
} // namespace meshmark

namespace meshmark
{
namespace
{
constexpr std::size_t kCrcBits = 16;
}

std::size_t EccPayloadBits(std::size_t embedded_bits)
{
  const std::size_t min = CodedLength(kCrcBits + 1);
  if (embedded_bits < min)
    throw std::invalid_argument(
      "error correction needs at least " + std::to_string(min) +
      " embedded bits (1 payload bit + 16 CRC bits + 6 tail bits, rate 1/2)");
  return embedded_bits / 2 - kTail - kCrcBits;
}

std::uint16_t Crc16(const Bits& bits)
{
  std::uint16_t crc = 0xFFFF;
  for (auto b : bits)
  {
    const bool top = ((crc >> 15) & 1u) != (b & 1u);
    crc = static_cast<std::uint16_t>(crc << 1);
    if (top)
      crc ^= 0x1021;
  }
  return crc;
}

Bits PrepareEmbeddedBits(const std::string& key,
  const std::string& payload_hex,
  std::size_t n,
  bool ecc)
{
  Bits coded;
  if (ecc)
  {
    Bits payload = ParseHexBits(payload_hex, EccPayloadBits(n));
    const std::uint16_t crc = Crc16(payload);
    for (int b = 15; b >= 0; --b)
      payload.push_back(static_cast<std::uint8_t>((crc >> b) & 1));
    coded = ConvolutionalEncode(payload);
    coded.resize(n, 0);
  }
  else
    coded = ParseHexBits(payload_hex, n);
  return Whiten(coded, key);
}

ExtractedPayload InterpretSoftBits(const std::string& key,
  const std::vector<double>& method_soft,
  bool ecc)
{
  ExtractedPayload r;
  const Bits w = WhiteningBits(key, method_soft.size());
  r.soft.resize(method_soft.size());
  r.bits.resize(method_soft.size());
  for (std::size_t i = 0; i < method_soft.size(); ++i)
  {
    r.soft[i] = w[i] ? -method_soft[i] : method_soft[i];
    r.bits[i] = r.soft[i] > 0 ? 1 : 0;
  }
  if (!ecc)
  {
    r.payload = r.bits;
    return r;
  }
  const std::size_t p = EccPayloadBits(method_soft.size());
  Bits decoded = ViterbiDecode(r.soft, p + kCrcBits);
  Bits crcBits(decoded.begin() + static_cast<long>(p), decoded.end());
  decoded.resize(p);
  std::uint16_t crc = 0;
  for (auto b : crcBits)
    crc = static_cast<std::uint16_t>((crc << 1) | b);
  r.decoded_ok = crc == Crc16(decoded);
  r.payload = decoded;
  return r;
}

PayloadComparison CompareWithExpected(const ExtractedPayload& got,
  const std::string& expect_hex,
  bool ecc)
{
  const std::size_t n = got.bits.size();
  const Bits payload = ParseHexBits(expect_hex, ecc ? EccPayloadBits(n) : n);
  Bits want = payload;
  if (ecc)
  {
    Bits withCrc = payload;
    const std::uint16_t crc = Crc16(payload);
    for (int b = 15; b >= 0; --b)
      withCrc.push_back(static_cast<std::uint8_t>((crc >> b) & 1));
    want = ConvolutionalEncode(withCrc);
    want.resize(n, 0);
  }
  PayloadComparison c;
  c.ber = BitErrorRate(want, got.bits);
  c.correlation = BitCorrelation(want, got.bits);
  c.payload_ok = got.payload == payload;
  return c;
}
} // namespace meshmark
