// SPDX-License-Identifier: GPL-3.0-or-later
// The nesting-depth pre-pass in front of VTK's XML reader.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    meshmark::CheckXmlDepth(meshmark_fuzz::Bytes(data, size), "fuzz.vtp");
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
