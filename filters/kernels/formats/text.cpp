// SPDX-License-Identifier: GPL-3.0-or-later
#include "text.h"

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

std::string JsonText(const nlohmann::json& j, int indent)
{
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}
} // namespace meshmark
