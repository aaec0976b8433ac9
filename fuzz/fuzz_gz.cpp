// SPDX-License-Identifier: GPL-3.0-or-later
// gzip input: the capped inflater, then the parser the expanded bytes go
// to (the first byte chooses OFF or PLY, as .off.gz and .ply.gz do).
#include "formats/mesh_formats.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 1)
    return 0;
  try
  {
    const std::string bytes = meshmark::Gunzip(meshmark_fuzz::Bytes(data + 1, size - 1),
      "fuzz.gz",
      meshmark_fuzz::Limits().max_expanded_bytes);
    if (bytes.size() > meshmark_fuzz::Limits().max_expanded_bytes)
      std::abort();
    if (data[0] & 1)
      meshmark_fuzz::CheckMesh(meshmark::ParsePly(bytes, "fuzz.ply.gz", meshmark_fuzz::Limits()));
    else
      meshmark::ParseOff(bytes, "fuzz.off.gz", meshmark_fuzz::Limits());
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
