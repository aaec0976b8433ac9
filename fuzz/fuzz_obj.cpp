// SPDX-License-Identifier: GPL-3.0-or-later
// The OBJ pre-pass that stands between a file and VTK's OBJ reader.
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    meshmark::CheckObj(meshmark_fuzz::Bytes(data, size), "fuzz.obj", meshmark_fuzz::Limits());
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
