// SPDX-License-Identifier: GPL-3.0-or-later
// The glTF reader (.glb and .gltf: the bytes decide), and the faithful copy
// of what it read with every point moved.
#include "formats/gltf.h"

#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    const std::string bytes = meshmark_fuzz::Bytes(data, size);
    const meshmark::MeshData m = meshmark::ParseGltf(bytes, "fuzz.glb", meshmark_fuzz::Limits());
    meshmark_fuzz::CheckMesh(m);
    std::vector<double> moved = m.xyz;
    for (std::size_t i = 0; i < moved.size(); ++i)
      moved[i] += (i % 3 == 0) ? 0.5 : -0.25;
    const auto copy =
      meshmark::PatchGltf(bytes, "fuzz.glb", "copy.glb", moved, meshmark_fuzz::Limits());
    if (copy.empty() || copy.front().path != "copy.glb")
      std::abort();
    if (copy.size() == 1)
      meshmark_fuzz::CheckMesh(
        meshmark::ParseGltf(copy.front().bytes, "copy.glb", meshmark_fuzz::Limits()));
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
