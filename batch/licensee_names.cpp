// SPDX-License-Identifier: GPL-3.0-or-later
#include "licensee_names.h"

#include "formats/text.h"

#include <utf8proc.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace meshmark
{
namespace
{
std::string Quoted(const std::string& s)
{
  return JsonText(nlohmann::json(s));
}

std::string CodePoint(std::uint32_t c)
{
  char b[16];
  std::snprintf(b, sizeof b, "U+%04X", static_cast<unsigned>(c));
  return b;
}

// Invisible though not default-ignorable: the Hangul fillers and the
// braille blank render as nothing in most fonts.
bool InvisibleFiller(std::uint32_t c)
{
  return c == 0x115F || c == 0x1160 || c == 0x3164 || c == 0xFFA0 || c == 0x2800;
}

bool WhiteSpace(std::uint32_t c)
{
  const auto cat = utf8proc_category(static_cast<utf8proc_int32_t>(c));
  return c == ' ' || (c >= 0x09 && c <= 0x0D) || c == 0x85 || cat == UTF8PROC_CATEGORY_ZS ||
         cat == UTF8PROC_CATEGORY_ZL || cat == UTF8PROC_CATEGORY_ZP;
}
} // namespace

void CheckLicenseeName(const std::string& name)
{
  if (name.empty())
    throw std::invalid_argument("a licensee name is empty");
  if (name.size() > 128)
    throw std::invalid_argument(
      "licensee name " + Quoted(name.substr(0, 40) + "...") + " is longer than 128 bytes");
  if (!IsValidUtf8(name))
    throw std::invalid_argument("a licensee name is not UTF-8 text");
  std::uint32_t first = 0, last = 0;
  for (std::size_t i = 0; i < name.size();)
  {
    const Utf8Char u = DecodeUtf8(name, i);
    const std::uint32_t c = u.code_point;
    i += u.length;
    if (c == '/' || c == '\\')
      throw std::invalid_argument("licensee name " + Quoted(name) + " holds a path separator");
    const utf8proc_property_t* p = utf8proc_get_property(static_cast<utf8proc_int32_t>(c));
    const auto cat = p->category;
    if (cat == UTF8PROC_CATEGORY_CC)
      throw std::invalid_argument(
        "licensee name " + Quoted(name) + " holds a control character (" + CodePoint(c) + ")");
    if (cat == UTF8PROC_CATEGORY_CF || p->ignorable || InvisibleFiller(c))
      throw std::invalid_argument("licensee name " + Quoted(name) +
                                  " holds an invisible or format character (" + CodePoint(c) +
                                  "): two names that look the same must be the same");
    if (cat == UTF8PROC_CATEGORY_CN || cat == UTF8PROC_CATEGORY_CO || cat == UTF8PROC_CATEGORY_CS)
      throw std::invalid_argument("licensee name " + Quoted(name) +
                                  " holds an unassigned or private-use code point (" +
                                  CodePoint(c) + ")");
    if (cat == UTF8PROC_CATEGORY_ZL || cat == UTF8PROC_CATEGORY_ZP)
      throw std::invalid_argument("licensee name " + Quoted(name) +
                                  " holds a line or paragraph separator (" + CodePoint(c) + ")");
    if (first == 0 && i == u.length)
      first = c;
    last = c;
  }
  if (WhiteSpace(first) || WhiteSpace(last))
    throw std::invalid_argument(
      "licensee name " + Quoted(name) + " starts or ends with white space");
  if (name == "." || name == "..")
    throw std::invalid_argument("licensee name " + Quoted(name) + " would escape the output tree");
  if (name[0] == '.')
    throw std::invalid_argument(
      "licensee name " + Quoted(name) + " starts with '.' (hidden and temporary files do)");
}

std::string FoldLicenseeName(const std::string& name)
{
  utf8proc_uint8_t* out = nullptr;
  const utf8proc_ssize_t n = utf8proc_map(reinterpret_cast<const utf8proc_uint8_t*>(name.data()),
    static_cast<utf8proc_ssize_t>(name.size()),
    &out,
    static_cast<utf8proc_option_t>(UTF8PROC_STABLE | UTF8PROC_COMPOSE | UTF8PROC_CASEFOLD));
  if (n < 0)
  {
    std::free(out);
    throw std::invalid_argument(
      std::string("licensee name: ") + utf8proc_errmsg(static_cast<utf8proc_ssize_t>(n)));
  }
  std::string folded(reinterpret_cast<const char*>(out), static_cast<std::size_t>(n));
  std::free(out);
  return folded;
}
} // namespace meshmark
