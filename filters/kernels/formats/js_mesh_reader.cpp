// SPDX-License-Identifier: GPL-3.0-or-later
// The JavaScript mesh modules of the npm mesh packages (mesh_formats.h).
#include "formats/mesh_formats.h"

#include "formats/byte_cursor.h"

#include <cctype>
#include <string>
#include <vector>

namespace meshmark
{
namespace
{
// Parses the nested JSON number array that follows `key` (e.g. "positions").
std::vector<std::vector<double>> JsArrayAfter(const std::string& text,
  const std::string& key,
  const std::string& name)
{
  const std::size_t at = text.find(key);
  if (at == std::string::npos)
    throw InputError(name + ": no '" + key + "' array in JavaScript mesh module");
  std::size_t p = text.find('[', at);
  if (p == std::string::npos)
    throw InputError(name + ": '" + key + "' is not followed by an array");
  ++p; // outer '['
  std::vector<std::vector<double>> rows;
  const char* s = text.data();
  const std::size_t n = text.size();
  for (;;)
  {
    while (p < n && (std::isspace(static_cast<unsigned char>(s[p])) || s[p] == ','))
      ++p;
    if (p >= n)
      throw InputError(name + ": truncated '" + key + "' array");
    if (s[p] == ']')
      break;
    if (s[p] != '[')
      throw InputError(name + ": unexpected character in '" + key + "' array");
    ++p;
    std::vector<double> row;
    for (;;)
    {
      while (p < n && (std::isspace(static_cast<unsigned char>(s[p])) || s[p] == ','))
        ++p;
      if (p >= n)
        throw InputError(name + ": truncated '" + key + "' array");
      if (s[p] == ']')
      {
        ++p;
        break;
      }
      double v;
      auto r = parse::ScanNumber(s + p, s + n, v);
      if (r.ec != std::errc())
        throw InputError(name + ": bad number in '" + key + "' array");
      row.push_back(v);
      p = static_cast<std::size_t>(r.ptr - s);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}
} // namespace

PolygonMesh ParseJsMesh(const std::string& text, const std::string& name, const ReadLimits& limits)
{
  const auto pos = JsArrayAfter(text, "positions", name);
  if (pos.size() > limits.max_vertices)
    throw InputError(name + ": " + std::to_string(pos.size()) + " vertices is over the limit of " +
                     std::to_string(limits.max_vertices) + " (--max-vertices)");
  const auto cells = JsArrayAfter(text, "cells", name);
  PolygonMesh m;
  m.xyz.reserve(3 * pos.size());
  for (const auto& p : pos)
  {
    if (p.size() != 3)
      throw InputError(name + ": a position does not have 3 coordinates");
    m.xyz.insert(m.xyz.end(), p.begin(), p.end());
  }
  for (const auto& c : cells)
  {
    for (double v : c)
    {
      if (v < 0 || v >= static_cast<double>(pos.size()) || v != static_cast<double>(Index(v)))
        throw InputError(name + ": cell index " + std::to_string(v) + " out of range");
      m.conn.push_back(static_cast<Index>(v));
    }
    m.offsets.push_back(static_cast<Index>(m.conn.size()));
  }
  return m;
}
} // namespace meshmark
