// SPDX-License-Identifier: GPL-3.0-or-later
// The OBJ reader, and the faithful copy of what it read (every vertex
// moved, every normal turned).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    const std::string bytes = meshmark_fuzz::Bytes(data, size);
    const meshmark::MeshData m = meshmark::ParseObj(bytes, "fuzz.obj", meshmark_fuzz::Limits());
    meshmark_fuzz::CheckMesh(m);
    std::vector<double> moved = m.xyz;
    for (std::size_t i = 0; i < moved.size(); ++i)
      moved[i] += (i % 3 == 0) ? 0.5 : -0.25;
    const std::string copy = meshmark::PatchObj(bytes, "fuzz.obj", moved, meshmark_fuzz::Limits());
    if (meshmark::ParseObj(copy, "copy.obj", meshmark_fuzz::Limits()).xyz != moved)
      std::abort();
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
