// SPDX-License-Identifier: GPL-3.0-or-later
// STL, ASCII and binary (mesh_readers.h).
#include "formats/mesh_readers.h"

#include "formats/byte_cursor.h"
#include "formats/text.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>

namespace meshmark
{
using namespace parse;

namespace
{
struct FloatKey
{
  float v[3];
  bool operator==(const FloatKey& o) const { return std::memcmp(v, o.v, sizeof v) == 0; }
};
struct FloatKeyHash
{
  std::size_t operator()(const FloatKey& k) const
  {
    std::uint32_t b[3];
    std::memcpy(b, k.v, sizeof b);
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint32_t x : b)
      h = (h ^ x) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

// Merges equal points in order of first use and keeps the triangles that
// stay non-degenerate.
class StlBuilder
{
public:
  StlBuilder(MeshData& m, const ByteCursor& c)
    : M(m)
    , C(c)
  {
    M.single_precision = true;
  }
  void Triangle(const float (&p)[3][3])
  {
    Index id[3];
    for (int k = 0; k < 3; ++k)
    {
      FloatKey key{ { p[k][0], p[k][1], p[k][2] } };
      if (!std::isfinite(key.v[0]) || !std::isfinite(key.v[1]) || !std::isfinite(key.v[2]))
        C.Fail("triangle " + std::to_string(Triangles) + " has a non-finite coordinate");
      auto [it, added] = Ids.emplace(key, static_cast<Index>(M.num_points()));
      if (added)
        for (float v : key.v)
          M.xyz.push_back(v);
      id[k] = it->second;
    }
    ++Triangles;
    if (id[0] == id[1] || id[1] == id[2] || id[0] == id[2])
      return;
    M.polys.conn.insert(M.polys.conn.end(), id, id + 3);
    M.polys.offsets.push_back(static_cast<Index>(M.polys.conn.size()));
  }

private:
  MeshData& M;
  const ByteCursor& C;
  std::unordered_map<FloatKey, Index, FloatKeyHash> Ids;
  std::size_t Triangles = 0;
};
} // namespace

MeshData ParseStl(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  MeshData m;
  // Binary: exactly 84 + 50 n bytes. A binary file's header may begin
  // with "solid" too, so the size decides first.
  if (bytes.size() >= 84)
  {
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4); // little-endian on every platform we build for
    if (84 + 50ull * n == bytes.size())
    {
      ByteCursor c(bytes, name, "binary STL");
      if (n > limits.MaxFaces())
        c.Fail(std::to_string(n) + " triangles is over the limit of " +
               std::to_string(limits.MaxFaces()));
      c.Skip(84);
      StlBuilder b(m, c);
      for (std::uint32_t t = 0; t < n; ++t)
      {
        c.Skip(12); // normal
        float p[3][3];
        for (auto& v : p)
          for (float& x : v)
            x = static_cast<float>(c.Binary(Scalar::F32, true));
        c.Skip(2);
        b.Triangle(p);
        if (m.num_points() > limits.max_vertices)
          c.Fail("more vertices than the limit of " + std::to_string(limits.max_vertices));
      }
      return m;
    }
  }
  ByteCursor c(bytes, name, "STL");
  const std::string_view first = c.Word();
  if (first != "solid")
  {
    if (bytes.size() >= 84)
    {
      std::uint32_t n;
      std::memcpy(&n, bytes.data() + 80, 4);
      throw InputError(name + ": a binary STL file must hold 84 + 50 x " + std::to_string(n) +
                       " = " + std::to_string(84 + 50ull * n) + " bytes, this one holds " +
                       std::to_string(bytes.size()) + " (truncated or not STL)");
    }
    c.Fail("not an STL file (too short for binary STL, and no 'solid' keyword)");
  }
  c.Line(); // solid name
  StlBuilder b(m, c);
  for (;;)
  {
    const std::string_view w = c.Word();
    if (w.empty())
      c.Fail("truncated: no 'endsolid'");
    if (w == "endsolid")
    {
      c.Line();
      // Several solids may follow one another.
      const std::string_view more = c.Word();
      if (more.empty())
        break;
      if (more != "solid")
        c.Fail("unexpected " + Quote(more) + " after 'endsolid'");
      c.Line();
      continue;
    }
    if (w != "facet")
      c.Fail("expected 'facet', got " + Quote(w));
    if (c.Word() != "normal")
      c.Fail("expected 'normal' after 'facet'");
    for (int k = 0; k < 3; ++k)
      c.Number("normal component");
    if (c.Word() != "outer" || c.Word() != "loop")
      c.Fail("expected 'outer loop'");
    float p[3][3];
    for (auto& v : p)
    {
      if (c.Word() != "vertex")
        c.Fail("expected 'vertex' (an STL facet has exactly 3)");
      for (float& x : v)
        x = static_cast<float>(c.Number("vertex coordinate"));
    }
    if (c.Word() != "endloop")
      c.Fail("expected 'endloop'");
    if (c.Word() != "endfacet")
      c.Fail("expected 'endfacet'");
    b.Triangle(p);
    if (m.polys.size() > limits.MaxFaces() || m.num_points() > limits.max_vertices)
      c.Fail("more triangles or vertices than the limits");
  }
  return m;
}
} // namespace meshmark
