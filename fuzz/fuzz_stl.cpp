// SPDX-License-Identifier: GPL-3.0-or-later
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    meshmark_fuzz::CheckMesh(
      meshmark::ParseStl(meshmark_fuzz::Bytes(data, size), "fuzz.stl", meshmark_fuzz::Limits()));
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
