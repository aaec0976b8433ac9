// SPDX-License-Identifier: GPL-3.0-or-later
#include "crypto/keyed_prf.h"

#include <cmath>
#include <cstring>
#include <sodium.h>
#include <stdexcept>

namespace meshmark
{
namespace
{
void EnsureSodium()
{
  static const bool ok = sodium_init() >= 0;
  if (!ok)
  {
    throw std::runtime_error("libsodium failed to initialise");
  }
}
} // namespace

KeyedStream::KeyedStream(const std::string& key, const std::string& purpose)
  : Used(0)
  , Counter(0)
{
  EnsureSodium();
  static const char personal[] = "meshmark-key"; // domain separation
  std::array<unsigned char, 32> master;
  crypto_generichash_state st;
  crypto_generichash_init(&st, nullptr, 0, master.size());
  crypto_generichash_update(
    &st, reinterpret_cast<const unsigned char*>(personal), sizeof(personal));
  crypto_generichash_update(&st, reinterpret_cast<const unsigned char*>(key.data()), key.size());
  crypto_generichash_final(&st, master.data(), master.size());
  crypto_generichash(Subkey.data(),
    Subkey.size(),
    reinterpret_cast<const unsigned char*>(purpose.data()),
    purpose.size(),
    master.data(),
    master.size());
  sodium_memzero(master.data(), master.size());
  Used = Block.size();
}

void KeyedStream::Refill()
{
  static const unsigned char nonce[crypto_stream_chacha20_ietf_NONCEBYTES] = { 0 };
  std::memset(Block.data(), 0, Block.size());
  crypto_stream_chacha20_ietf_xor_ic(
    Block.data(), Block.data(), Block.size(), nonce, Counter, Subkey.data());
  Counter += static_cast<std::uint32_t>(Block.size() / 64);
  Used = 0;
}

std::uint64_t KeyedStream::NextU64()
{
  if (Used + 8 > Block.size())
  {
    Refill();
  }
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i)
  {
    v = (v << 8) | Block[Used + i];
  }
  Used += 8;
  return v;
}

double KeyedStream::NextDouble()
{
  return static_cast<double>(NextU64() >> 11) * 0x1.0p-53;
}

std::uint64_t KeyedStream::NextBelow(std::uint64_t n)
{
  if (n == 0)
  {
    throw std::invalid_argument("NextBelow(0)");
  }
  // Rejection sampling: accept only values below the largest multiple of n.
  const std::uint64_t limit = UINT64_MAX - (UINT64_MAX % n);
  std::uint64_t v;
  do
  {
    v = NextU64();
  } while (v >= limit);
  return v % n;
}

double KeyedStream::NextGaussian()
{
  if (HasSpareGaussian)
  {
    HasSpareGaussian = false;
    return SpareGaussian;
  }
  double u1;
  do
  {
    u1 = NextDouble();
  } while (u1 <= 0.0);
  const double u2 = NextDouble();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double t = 2.0 * M_PI * u2;
  SpareGaussian = r * std::sin(t);
  HasSpareGaussian = true;
  return r * std::cos(t);
}

std::array<double, 3> KeyedStream::NextUnitVector()
{
  // Uniform on the sphere: z uniform in [-1, 1], azimuth uniform.
  const double z = 2.0 * NextDouble() - 1.0;
  const double phi = 2.0 * M_PI * NextDouble();
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  return { s * std::cos(phi), s * std::sin(phi), z };
}

std::vector<std::size_t> KeyedStream::Permutation(std::size_t n)
{
  std::vector<std::size_t> p(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    p[i] = i;
  }
  for (std::size_t i = n; i > 1; --i)
  {
    const std::size_t j = static_cast<std::size_t>(NextBelow(i));
    std::swap(p[i - 1], p[j]);
  }
  return p;
}

std::vector<std::uint8_t> KeyedStream::Bits(std::size_t n)
{
  std::vector<std::uint8_t> bits(n);
  std::uint64_t word = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (i % 64 == 0)
    {
      word = NextU64();
    }
    bits[i] = static_cast<std::uint8_t>((word >> (63 - i % 64)) & 1u);
  }
  return bits;
}

std::string SeedKey(std::uint64_t seed)
{
  return "seed:" + std::to_string(seed);
}
KeyedMacer::KeyedMacer(const std::string& key, const std::string& purpose)
{
  EnsureSodium();
  static_assert(crypto_auth_hmacsha256_KEYBYTES == 32, "HMAC-SHA256 takes 32-byte keys");
  KeyedStream s(key, purpose);
  for (std::size_t i = 0; i < Key.size(); i += 8)
  {
    const std::uint64_t w = s.NextU64();
    for (std::size_t j = 0; j < 8 && i + j < Key.size(); ++j)
      Key[i + j] = static_cast<unsigned char>(w >> (8 * j));
  }
}

KeyedMacer::~KeyedMacer()
{
  sodium_memzero(Key.data(), Key.size());
}

std::array<unsigned char, 32> KeyedMacer::MacBytes(std::string_view message) const
{
  std::array<unsigned char, crypto_auth_hmacsha256_BYTES> tag{};
  crypto_auth_hmacsha256(
    tag.data(), reinterpret_cast<const unsigned char*>(message.data()), message.size(), Key.data());
  return tag;
}

std::string KeyedMacer::Mac(std::string_view message) const
{
  const auto tag = MacBytes(message);
  char hex[2 * crypto_auth_hmacsha256_BYTES + 1];
  sodium_bin2hex(hex, sizeof hex, tag.data(), tag.size());
  return hex;
}

std::string KeyedMac(const std::string& key, const std::string& purpose, const std::string& message)
{
  return KeyedMacer(key, purpose).Mac(message);
}

std::string KeyFingerprint(const std::string& key)
{
  return KeyedMac(key, "key-fingerprint", "meshmark key fingerprint").substr(0, 16);
}

std::string Sha256Hex(const std::string& bytes)
{
  EnsureSodium();
  std::array<unsigned char, crypto_hash_sha256_BYTES> h{};
  crypto_hash_sha256(h.data(), reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  char hex[2 * crypto_hash_sha256_BYTES + 1];
  sodium_bin2hex(hex, sizeof hex, h.data(), h.size());
  return hex;
}

bool MacEqual(const std::string& a, const std::string& b)
{
  return a.size() == b.size() && sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}
} // namespace meshmark
