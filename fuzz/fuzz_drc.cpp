// SPDX-License-Identifier: GPL-3.0-or-later
// Draco's decoder as MeshMark calls it (.drc files and glTF's
// KHR_draco_mesh_compression).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    meshmark_fuzz::CheckMesh(
      meshmark::ParseDraco(meshmark_fuzz::Bytes(data, size), "fuzz.drc", meshmark_fuzz::Limits()));
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
