// SPDX-License-Identifier: GPL-3.0-or-later
// The normal-bins kernel without VTK: every marked bin moved toward its bit and read back.
#include "formats/mesh_readers.h"
#include "mesh/parallel_for.h"
#include "normal_bins_watermark.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace meshmark;

TEST(NormalBinKernel, EmbedMovesEveryMarkedBinTowardItsBitAndReadsBack)
{
  const TriMesh m = meshmark_test::BumpyEllipsoid(4);
  const auto centres = BinCentresFor(1, 0, 40, "kernel key");
  const auto radii = BinRadii(centres, 10 * M_PI / 180);
  BinEligibility elig;
  bool relaxed = false;
  const std::size_t nbits = 12;
  const NormalBinLayout L =
    MakeNormalBinLayoutFor(nbits, m.view(), centres, radii, false, false, elig, &relaxed);
  EXPECT_FALSE(relaxed);
  const auto selected = SelectEligibleBins("kernel key", L.eligible, nbits);
  ASSERT_EQ(selected.size(), nbits);
  const auto b8 = meshmark_test::KeyBits(nbits, 5);
  const std::vector<unsigned char> bits(b8.begin(), b8.end());
  NormalBinOptions o;
  const NormalBinEmbedResult r = NormalBinEmbed(m.view(), L, selected, bits, o, SequentialFor);
  EXPECT_EQ(r.unreached, 0u);
  EXPECT_GT(r.optimised_vertices, 0u);
  ASSERT_EQ(r.shift.size(), nbits);
  const TriMeshView marked{ r.xyz.data(), m.num_vertices(), m.tri.data(), m.num_faces() };
  const NormalBinReading read = NormalBinRead(marked, L, selected, o.delta_max);
  for (std::size_t i = 0; i < nbits; ++i)
  {
    EXPECT_GT(r.shift[i], 0.0) << i;
    EXPECT_EQ(read.soft[i] > 0, bits[i] != 0) << i << " soft " << read.soft[i];
  }
  // The same with a parallel runner that splits every range: the same bytes.
  const ParallelFor split = [](std::size_t b, std::size_t e, const auto& body)
  {
    for (std::size_t i = b; i < e; ++i)
      body(i, i + 1);
  };
  const NormalBinEmbedResult r2 = NormalBinEmbed(m.view(), L, selected, bits, o, split);
  EXPECT_EQ(r2.xyz, r.xyz);
}
