// SPDX-License-Identifier: GPL-3.0-or-later
// OFF, with its optional normals and colours and '#' comments
// (mesh_formats.h).
#include "formats/mesh_formats.h"

#include "formats/byte_cursor.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace meshmark
{
using namespace parse;

PolygonMesh ParseOff(const std::string& text, const std::string& name, const ReadLimits& limits)
{
  constexpr std::uint64_t kAny = std::numeric_limits<std::uint64_t>::max();
  ByteCursor c(text, name, "OFF", '#');
  const std::string_view head = c.Word();
  if (head.empty())
    throw InputError(name + ": empty file");
  const std::string h(head);
  std::uint64_t nv = 0;
  if (h.size() >= 3 && h.compare(h.size() - 3, 3, "OFF") == 0)
    nv = c.Count("vertex count", kAny);
  else
  {
    // Header keyword is optional in some writers: the first word is the count.
    auto r = std::from_chars(h.data(), h.data() + h.size(), nv);
    if (r.ec != std::errc() || r.ptr != h.data() + h.size())
      throw InputError(name + ": not an OFF file (starts with " + Quote(h.substr(0, 20)) + ")");
  }
  const std::uint64_t nf = c.Count("face count", kAny);
  c.Count("edge count", kAny);
  const bool has_normals = h.find('N') != std::string::npos && h != "OFF";
  const bool has_colors = h.find('C') != std::string::npos;
  // Counts against the limits and the bytes left (a number takes at least
  // two: a digit and a separator) before anything is allocated.
  if (nv > limits.max_vertices)
    c.Fail(std::to_string(nv) + " vertices is over the limit of " +
           std::to_string(limits.max_vertices) + " (--max-vertices)");
  if (nf > limits.MaxFaces())
    c.Fail(std::to_string(nf) + " faces is over the limit of " + std::to_string(limits.MaxFaces()));
  if (6 * nv + 4 * nf > c.Left() + 1)
    c.Fail("truncated: the header declares " + std::to_string(nv) + " vertices and " +
           std::to_string(nf) + " faces, more than the " + std::to_string(c.Left()) +
           " bytes after it hold");
  PolygonMesh m;
  m.xyz.resize(3 * nv);
  for (std::size_t i = 0; i < nv; ++i)
  {
    for (int k = 0; k < 3; ++k)
      m.xyz[3 * i + k] = c.Number("vertex coordinate");
    CheckFinite(c, &m.xyz[3 * i], i);
    if (has_normals)
      for (int k = 0; k < 3; ++k)
        c.Number("vertex normal");
    if (has_colors)
      c.EndOfLine();
  }
  m.offsets.reserve(nf + 1);
  m.conn.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
  {
    const std::uint64_t n = c.Count("face size", c.Left() / 2 + 1);
    for (std::uint64_t k = 0; k < n; ++k)
    {
      const std::uint64_t idx = c.Count("vertex index", kAny);
      if (idx >= nv)
        c.Fail("face " + std::to_string(f) + " uses vertex " + std::to_string(idx) +
               ", but there are only " + std::to_string(nv) + " vertices");
      m.conn.push_back(static_cast<Index>(idx));
    }
    m.offsets.push_back(static_cast<Index>(m.conn.size()));
    c.EndOfLine(); // optional face colour
  }
  return m;
}
} // namespace meshmark
