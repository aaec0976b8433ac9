// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/text.h"

#include <algorithm>
#include <cstdio>

namespace meshmark
{
Utf8Char DecodeUtf8(const std::string& s, std::size_t i)
{
  const auto c = static_cast<unsigned char>(s[i]);
  if (c < 0x80)
    return { c, 1 };
  std::size_t len;
  std::uint32_t cp;
  if (c >= 0xc2 && c <= 0xdf)
  {
    len = 2;
    cp = c & 0x1fu;
  }
  else if (c >= 0xe0 && c <= 0xef)
  {
    len = 3;
    cp = c & 0x0fu;
  }
  else if (c >= 0xf0 && c <= 0xf4)
  {
    len = 4;
    cp = c & 0x07u;
  }
  else
    return {};
  if (i + len > s.size())
    return {};
  for (std::size_t k = 1; k < len; ++k)
  {
    const auto d = static_cast<unsigned char>(s[i + k]);
    if ((d & 0xc0u) != 0x80u)
      return {};
    cp = (cp << 6) | (d & 0x3fu);
  }
  if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10ffff)) ||
      (cp >= 0xd800 && cp <= 0xdfff))
    return {};
  return { cp, len };
}

bool IsValidUtf8(const std::string& s)
{
  for (std::size_t i = 0; i < s.size();)
  {
    const Utf8Char u = DecodeUtf8(s, i);
    if (u.length == 0)
      return false;
    i += u.length;
  }
  return true;
}

std::string NumberWithDigits(double v, int digits)
{
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::size_t JsonNestingDepth(const std::string& text, std::size_t max_depth)
{
  std::size_t depth = 0, deepest = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i)
  {
    const char c = text[i];
    if (inString)
    {
      if (c == '\\')
        ++i; // the escaped character, whatever it is
      else if (c == '"')
        inString = false;
      continue;
    }
    if (c == '"')
      inString = true;
    else if (c == '[' || c == '{')
    {
      deepest = std::max(deepest, ++depth);
      if (deepest > max_depth)
        return deepest;
    }
    else if ((c == ']' || c == '}') && depth > 0)
      --depth;
  }
  return deepest;
}

nlohmann::json ParseJsonBounded(const std::string& text, std::size_t max_depth, std::string* why)
{
  if (JsonNestingDepth(text, max_depth) > max_depth)
  {
    if (why)
      *why = "nested deeper than " + std::to_string(max_depth) + " levels";
    return nlohmann::json(nlohmann::json::value_t::discarded);
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() && why)
  {
    try
    {
      (void)nlohmann::json::parse(text);
    }
    catch (const nlohmann::json::exception& e)
    {
      *why = e.what();
    }
  }
  return j;
}

std::string JsonText(const nlohmann::json& j, int indent)
{
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}
int Base64Value(char c)
{
  if (c >= 'A' && c <= 'Z')
    return c - 'A';
  if (c >= 'a' && c <= 'z')
    return c - 'a' + 26;
  if (c >= '0' && c <= '9')
    return c - '0' + 52;
  if (c == '+')
    return 62;
  if (c == '/')
    return 63;
  return -1;
}

std::string Base64Encode(const std::string& bytes)
{
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3)
  {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k)
      out.push_back(k <= n ? digits[(v >> (18 - 6 * k)) & 63] : '=');
  }
  return out;
}

bool Base64Decode(const std::string& text, std::string& bytes)
{
  bytes.clear();
  if (text.size() % 4 != 0)
    return false;
  bytes.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4)
  {
    const bool last = i + 4 == text.size();
    std::uint32_t v = 0;
    std::size_t pad = 0;
    for (std::size_t k = 0; k < 4; ++k)
    {
      const char c = text[i + k];
      if (c == '=' && last && k >= 2)
      {
        ++pad;
        v <<= 6;
        continue;
      }
      const int d = Base64Value(c);
      if (d < 0 || pad > 0)
        return false;
      v = (v << 6) | static_cast<std::uint32_t>(d);
    }
    for (std::size_t k = 0; k < 3 - pad; ++k)
      bytes.push_back(static_cast<char>((v >> (16 - 8 * k)) & 0xFF));
  }
  return true;
}
} // namespace meshmark
