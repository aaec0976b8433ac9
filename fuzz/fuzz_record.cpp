// SPDX-License-Identifier: GPL-3.0-or-later
// The owners' records of normal-bins and surface-private. Each input is
// re-signed with the fuzzer's key first, so that the checks behind the MAC
// are reached (a forged record with a valid MAC must still be refused when
// its values make no sense).
#include "fuzz_common.h"
#include "normal_bins_record.h"
#include "surface_private.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string key = "fuzz key";
  const std::string text = meshmark_fuzz::Bytes(data, size);
  try
  {
    meshmark::ReadNormalBinRecord(text, key); // as found: the MAC fails
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  try
  {
    const meshmark::NormalBinRecord r =
      meshmark::ReadNormalBinRecord(meshmark::ResignNormalBinRecord(text, key), key);
    // What an accepted record promises the extraction.
    if (r.bits == 0 || r.bits > r.layout.centres.size() || !(r.reference.scale > 0))
      std::abort();
    for (double rad : r.layout.radii)
      if (!(rad > 0 && rad <= M_PI / 2))
        std::abort();
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  try
  {
    const meshmark::SurfacePrivateRecord r =
      meshmark::ReadSurfaceRecord(meshmark::ResignSurfaceRecord(text, key), key);
    if (r.bits == 0 || r.patches.centres.size() < r.bits ||
        r.patches.depth.size() != r.patches.centres.size() ||
        r.samples.size() != r.normals.size() || r.samples.size() % 3 != 0 ||
        !(r.reference.diagonal > 0))
      std::abort();
    for (const auto& t : r.templates)
      if (t.size() != r.samples.size() / 3)
        std::abort();
  }
  MESHMARK_FUZZ_EXPECTED_ERRORS
  return 0;
}
