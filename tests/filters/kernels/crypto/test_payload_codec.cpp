// SPDX-License-Identifier: GPL-3.0-or-later
// Payloads (crypto/payload_codec.h): hex and text, whitening, the error-correcting code.
#include "crypto/keyed_prf.h"
#include "crypto/payload_codec.h"
#include "formats/mesh_readers.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace meshmark;

TEST(Payload, HexIsMostSignificantBitFirst)
{
  EXPECT_EQ(BitsToString(ParseHexBits("a1", 8)), "10100001");
  EXPECT_EQ(BitsToString(ParseHexBits("0xF0", 8)), "11110000");
  EXPECT_EQ(BitsToHex(ParseHexBits("0123456789abcdef", 64)), "0123456789abcdef");
  EXPECT_EQ(BitsToString(ParseHexBits("e", 3)), "111");
}

TEST(Payload, HexErrors)
{
  EXPECT_THROW(ParseHexBits("abc", 16), std::invalid_argument);   // too short
  EXPECT_THROW(ParseHexBits("abcde", 16), std::invalid_argument); // too long
  EXPECT_THROW(ParseHexBits("zz", 8), std::invalid_argument);     // not hex
  EXPECT_THROW(ParseHexBits("f", 3), std::invalid_argument);      // unused low bit set
  EXPECT_NO_THROW(ParseHexBits("8", 1));
  EXPECT_THROW(ParseHexBits("1", 1), std::invalid_argument);
}

TEST(Payload, MessageIsUtf8BytesMsbFirstZeroPadded)
{
  const Bits b = MessageToBits("A", 16);
  EXPECT_EQ(BitsToString(b), "0100000100000000");
  EXPECT_THROW(MessageToBits("too long", 16), std::invalid_argument);
  EXPECT_EQ(BitsToHex(MessageToBits("\xc3\xa9", 16)), "c3a9");
}

TEST(Payload, BitsReadAsAMessageOnlyWhenTheyHoldText)
{
  std::string t;
  ASSERT_TRUE(BitsToMessage(MessageToBits("MeshMark", 64), t));
  EXPECT_EQ(t, "MeshMark");
  ASSERT_TRUE(BitsToMessage(MessageToBits("caf\xc3\xa9", 64), t));
  EXPECT_EQ(t, "caf\xc3\xa9");
  ASSERT_TRUE(BitsToMessage(MessageToBits("A", 13), t)); // 5 zero bits after the byte
  EXPECT_EQ(t, "A");
  const std::string before = t;
  EXPECT_FALSE(BitsToMessage(Bits(64, 0), t));                          // nothing
  EXPECT_FALSE(BitsToMessage(ParseHexBits("01ffffffffffffff", 64), t)); // a control byte
  EXPECT_FALSE(BitsToMessage(ParseHexBits("4100410000000000", 64), t)); // a zero inside
  EXPECT_FALSE(BitsToMessage(ParseHexBits("c3", 8), t));                // truncated UTF-8
  EXPECT_FALSE(BitsToMessage(ParseHexBits("c0af", 16), t));             // overlong
  EXPECT_FALSE(BitsToMessage(ParseHexBits("eda080", 24), t));           // a surrogate
  EXPECT_FALSE(BitsToMessage(ParseHexBits("41c", 12), t));              // a stray bit after "A"
  EXPECT_EQ(t, before);                                                 // untouched when false
}

TEST(Payload, WhiteningHidesAnAllZeroPayloadAndInverts)
{
  const Bits zero(64, 0);
  const Bits w = Whiten(zero, "key");
  const auto ones = std::count(w.begin(), w.end(), 1);
  EXPECT_GT(ones, 16);
  EXPECT_LT(ones, 48);
  EXPECT_EQ(Whiten(w, "key"), zero);
  EXPECT_NE(Whiten(zero, "other key"), w);
}

TEST(ErrorCorrection, RoundTripWithErrorsAndCrc)
{
  KeyedStream rng("seed", "ecc-test");
  for (int trial = 0; trial < 20; ++trial)
  {
    const Bits payload = rng.Bits(64);
    const std::string hex = BitsToHex(payload);
    const std::size_t n = CodedLength(64 + 16);
    ASSERT_EQ(EccPayloadBits(n), 64u);
    Bits embedded = PrepareEmbeddedBits("key", hex, n, true);
    std::vector<double> soft(n);
    for (std::size_t i = 0; i < n; ++i)
      soft[i] = embedded[i] ? 1.0 : -1.0;
    // Flip 6 bits spread over the word.
    for (std::size_t i = 5; i < n; i += n / 6)
      soft[i] = -soft[i];
    ExtractedPayload r = InterpretSoftBits("key", soft, true);
    EXPECT_TRUE(r.decoded_ok);
    EXPECT_EQ(BitsToHex(r.payload), hex);
    // Garbage does not pass the CRC (a 16-bit CRC passes noise 1 in 65536).
    std::vector<double> noise(n);
    for (auto& x : noise)
      x = rng.NextDouble() - 0.5;
    EXPECT_FALSE(InterpretSoftBits("key", noise, true).decoded_ok);
  }
}

TEST(ErrorCorrection, SoftDecisionsBeatHardOnes)
{
  // Two strong wrong bits next to each other and a weak wrong bit: soft
  // values let the decoder trust the confident bits.
  const Bits payload(40, 1);
  Bits coded = ConvolutionalEncode(payload);
  std::vector<double> soft(coded.size());
  for (std::size_t i = 0; i < coded.size(); ++i)
    soft[i] = coded[i] ? 1.0 : -1.0;
  for (std::size_t i : { 10u, 11u, 12u, 13u })
    soft[i] = -0.1 * soft[i];
  EXPECT_EQ(ViterbiDecode(soft, payload.size()), payload);
}
