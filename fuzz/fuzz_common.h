// SPDX-License-Identifier: GPL-3.0-or-later
// Shared by the fuzz targets: the limits they read with (small enough that
// a fuzzer's memory cap is never the finding), and the one rule: a parser
// may throw InputError (or std::invalid_argument for options), nothing else.
#pragma once

#include "formats/mesh_readers.h"
#include "mesh/mesh_types.h"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace meshmark_fuzz
{
inline meshmark::ReadLimits Limits()
{
  meshmark::ReadLimits l;
  l.max_vertices = 200000;
  l.max_expanded_bytes = 16 << 20;
  return l;
}

inline std::string Bytes(const std::uint8_t* data, std::size_t size)
{
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Every index of every cell within the points: what the readers promise.
inline void CheckMesh(const meshmark::MeshData& m)
{
  for (const meshmark::CellList* c : { &m.verts, &m.lines, &m.polys, &m.strips })
  {
    if (c->offsets.empty() || c->offsets.front() != 0 ||
        static_cast<std::size_t>(c->offsets.back()) != c->conn.size())
      std::abort();
    for (auto i : c->conn)
      if (i < 0 || static_cast<std::size_t>(i) >= m.num_points())
        std::abort();
  }
  if (m.xyz.size() % 3 != 0)
    std::abort();
}
} // namespace meshmark_fuzz

#define MESHMARK_FUZZ_EXPECTED_ERRORS                                                              \
  catch (const meshmark::InputError&) {}                                                           \
  catch (const std::invalid_argument&) {}
