// SPDX-License-Identifier: GPL-3.0-or-later
// Text from outside: UTF-8 decoding, and JSON text that never throws on a
// string that is not UTF-8 (file names and messages quoting a hostile
// file are bytes).
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace meshmark
{
/// The UTF-8 sequence starting at s[i]: its code point and length in
/// bytes, or length 0 when it is not valid UTF-8 (a stray continuation
/// byte, an overlong form, a surrogate, a code point past U+10FFFF, a
/// truncated sequence). Precondition: i < s.size().
struct Utf8Char
{
  std::uint32_t code_point = 0;
  std::size_t length = 0;
};
Utf8Char DecodeUtf8(const std::string& s, std::size_t i);

/// Whether every byte of s belongs to a valid UTF-8 sequence.
bool IsValidUtf8(const std::string& s);

/// j as JSON text (indent as nlohmann's dump: -1 compact); a string that
/// is not UTF-8 has its invalid bytes replaced by U+FFFD instead of
/// throwing.
std::string JsonText(const nlohmann::json& j, int indent = -1);

/// JSON from outside (a job file, a pipeline, an owner's record, a
/// registry's column, a worker's result) nests at most this deep: deeper
/// text is refused before it is parsed (serialising a value nested 10^5
/// deep overflows the stack).
constexpr std::size_t kMaxJsonDepth = 64;

/// The deepest nesting of arrays and objects in text (strings and their
/// escapes skipped), scanning no further than max_depth + 1 levels: a
/// linear pass with no allocation, for any bytes.
std::size_t JsonNestingDepth(const std::string& text, std::size_t max_depth = kMaxJsonDepth);

/// text parsed as JSON if it nests at most max_depth deep, else a discarded
/// value; never throws. why (if given) says what was wrong.
nlohmann::json ParseJsonBounded(const std::string& text,
  std::size_t max_depth = kMaxJsonDepth,
  std::string* why = nullptr);

/// v as printf's "%.<digits>g" (the one place messages, reports and the
/// registry's authenticated text format a number at a fixed precision).
std::string NumberWithDigits(double v, int digits);

/// The value of a base64 digit (RFC 4648: A-Z a-z 0-9 + /), -1 for any
/// other character.
int Base64Value(char c);
/// bytes as base64 text, '='-padded to a multiple of 4.
std::string Base64Encode(const std::string& bytes);
/// The bytes of strict base64 text (a multiple of 4 digits, padding only at
/// the end, nothing else); false for anything else.
bool Base64Decode(const std::string& text, std::string& bytes);
} // namespace meshmark
