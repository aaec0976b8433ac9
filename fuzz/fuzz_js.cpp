// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/mesh_formats.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    const meshmark::PolygonMesh m =
      meshmark::ParseJsMesh(meshmark_fuzz::Bytes(data, size), "fuzz.js", meshmark_fuzz::Limits());
    for (auto i : m.conn)
      if (i < 0 || static_cast<std::size_t>(i) >= m.num_vertices())
        std::abort();
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
