// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    meshmark_fuzz::CheckMesh(
      meshmark::ParsePly(meshmark_fuzz::Bytes(data, size), "fuzz.ply", meshmark_fuzz::Limits()));
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
