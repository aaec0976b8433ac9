// SPDX-License-Identifier: GPL-3.0-or-later
// Keyed pseudo-random streams. Every random choice in MeshMark comes from one
// of these, one stream per purpose, so that the same key gives the same
// output everywhere (no std::random_device, no std::*_distribution).
//
// Construction: master = BLAKE2b-256(key bytes, personalised "meshmark-key");
// subkey(purpose) = BLAKE2b-256(purpose, keyed with master); the stream is
// the ChaCha20 (IETF) keystream of subkey with a zero nonce (libsodium).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace meshmark
{
class KeyedStream
{
public:
  /// key: the secret bytes (any length, may be empty); purpose: names the use.
  KeyedStream(const std::string& key, const std::string& purpose);

  std::uint64_t NextU64();
  /// Uniform double in [0, 1) with 53 random bits.
  double NextDouble();
  /// Uniform integer in [0, n) without modulo bias; n > 0.
  std::uint64_t NextBelow(std::uint64_t n);
  /// Standard normal deviate (Box-Muller on NextDouble).
  double NextGaussian();
  /// Uniformly distributed unit vector in R^3.
  std::array<double, 3> NextUnitVector();
  /// A uniformly random permutation of 0..n-1 (Fisher-Yates).
  std::vector<std::size_t> Permutation(std::size_t n);
  /// n keystream bits (0/1).
  std::vector<std::uint8_t> Bits(std::size_t n);

private:
  void Refill();
  std::array<unsigned char, 32> Subkey;
  std::array<unsigned char, 512> Block;
  std::size_t Used;
  std::uint32_t Counter;
  bool HasSpareGaussian = false;
  double SpareGaussian = 0;
};

/// Key material for seeded (non-secret) randomness such as attacks: "seed:S".
std::string SeedKey(std::uint64_t seed);

/// HMAC-SHA256 of message under the subkey the key derives for purpose
/// (its KeyedStream's first 32 bytes), as 64 lowercase hex digits. The
/// owner's record and the registry authenticate their contents so.
std::string KeyedMac(const std::string& key,
  const std::string& purpose,
  const std::string& message);

/// KeyedMac for many messages under one (key, purpose): the subkey is
/// derived once. Mac(m) equals KeyedMac(key, purpose, m).
class KeyedMacer
{
public:
  KeyedMacer(const std::string& key, const std::string& purpose);
  ~KeyedMacer();
  KeyedMacer(const KeyedMacer&) = default;
  KeyedMacer& operator=(const KeyedMacer&) = default;
  /// The MAC as 64 lowercase hex digits.
  std::string Mac(std::string_view message) const;
  /// The MAC's 32 bytes.
  std::array<unsigned char, 32> MacBytes(std::string_view message) const;

private:
  std::array<unsigned char, 32> Key;
};

/// A keyed fingerprint that identifies a key without revealing it (16 hex
/// digits of KeyedMac over a fixed message): the registry stores this, never the key.
std::string KeyFingerprint(const std::string& key);

/// SHA-256 of bytes, as 64 lowercase hex digits.
std::string Sha256Hex(const std::string& bytes);
/// Constant-time comparison of two MACs (hex text).
bool MacEqual(const std::string& a, const std::string& b);
} // namespace meshmark
