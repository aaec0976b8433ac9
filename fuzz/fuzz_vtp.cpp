// SPDX-License-Identifier: GPL-3.0-or-later
// The validating pre-pass in front of VTK's XML reader.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    meshmark::CheckVtp(meshmark_fuzz::Bytes(data, size), "fuzz.vtp", meshmark_fuzz::Limits());
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
