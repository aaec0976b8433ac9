// SPDX-License-Identifier: GPL-3.0-or-later
// Text helpers (formats/text.h): UTF-8 and base64.
#include "formats/text.h"

#include <gtest/gtest.h>

using namespace meshmark;

// The soft-weighted agreement test: the binomial test for equal weights,
// conservative for any weights, and unmoved by bits read as zero.
TEST(Text, Utf8DecodingRefusesWhatIsNotUtf8)
{
  auto len = [](const std::string& s) { return DecodeUtf8(s, 0).length; };
  EXPECT_EQ(len("a"), 1u);
  EXPECT_EQ(len("\xc3\xa9"), 2u); // U+00E9
  EXPECT_EQ(DecodeUtf8("\xc3\xa9", 0).code_point, 0xe9u);
  EXPECT_EQ(len("\xe2\x82\xac"), 3u);     // U+20AC
  EXPECT_EQ(len("\xf0\x9f\x98\x80"), 4u); // U+1F600
  EXPECT_EQ(DecodeUtf8("\xf0\x9f\x98\x80", 0).code_point, 0x1f600u);
  EXPECT_EQ(len("\xe6"), 0u);             // Latin-1 byte, truncated
  EXPECT_EQ(len("\x80"), 0u);             // stray continuation byte
  EXPECT_EQ(len("\xc0\xaf"), 0u);         // overlong '/'
  EXPECT_EQ(len("\xe0\x80\xaf"), 0u);     // overlong
  EXPECT_EQ(len("\xed\xa0\x80"), 0u);     // surrogate U+D800
  EXPECT_EQ(len("\xf4\x90\x80\x80"), 0u); // past U+10FFFF
  EXPECT_EQ(len("\xc3("), 0u);            // bad continuation
  EXPECT_TRUE(IsValidUtf8("caf\xc3\xa9 \xe2\x82\xac"));
  EXPECT_TRUE(IsValidUtf8(""));
  EXPECT_FALSE(IsValidUtf8("m\xe6.off"));
  // JSON text replaces instead of throwing.
  const std::string t = JsonText(nlohmann::json{ { "input", "m\xe6.off" } });
  EXPECT_EQ(t, "{\"input\":\"m\xef\xbf\xbd.off\"}");
}

TEST(Text, Base64RoundTripsAndRefusesWhatIsNotStrictBase64)
{
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode(""), "");
  std::string bytes;
  for (int i = 0; i < 256; ++i)
    bytes.push_back(static_cast<char>(i));
  for (std::size_t n = 0; n < 8; ++n)
  {
    std::string back;
    ASSERT_TRUE(Base64Decode(Base64Encode(bytes.substr(n)), back));
    EXPECT_EQ(back, bytes.substr(n));
  }
  std::string out;
  for (const char* bad : { "Zm8", "Zm=8", "Z===", "Zm9v YmFy", "Zg==Zg==", "Zm9\x01" })
    EXPECT_FALSE(Base64Decode(bad, out)) << bad;
}
