// SPDX-License-Identifier: GPL-3.0-or-later
// lib3mf's reader as MeshMark calls it, and the copy of what it read.
#include "formats/threemf.h"

#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    const std::string bytes = meshmark_fuzz::Bytes(data, size);
    const meshmark::MeshData m = meshmark::ParseThreeMf(bytes, "fuzz.3mf", meshmark_fuzz::Limits());
    meshmark_fuzz::CheckMesh(m);
    std::vector<double> moved = m.xyz;
    for (double& v : moved)
      v += 0.125;
    meshmark_fuzz::CheckMesh(meshmark::ParseThreeMf(
      meshmark::PatchThreeMf(bytes, "fuzz.3mf", moved, meshmark_fuzz::Limits()),
      "copy.3mf",
      meshmark_fuzz::Limits()));
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
