// SPDX-License-Identifier: GPL-3.0-or-later
// The Cho kernel without VTK: both variants read back, whatever the runner.
#include "cho_vertex_norm.h"
#include "formats/mesh_readers.h"
#include "mesh/parallel_for.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

using namespace meshmark;

TEST(ChoKernel, BothVariantsReadBackAndAreIndependentOfTheRunner)
{
  const TriMesh m = meshmark_test::BumpyEllipsoid(4);
  const auto bits = meshmark_test::KeyBits(32, 9);
  const auto assignment = ChoBinAssignment("kernel key", 32);
  for (ChoVariant v : { ChoVariant::Mean, ChoVariant::Variance })
  {
    ChoOptions o;
    o.variant = v;
    o.strength = v == ChoVariant::Mean ? kChoMeanDefaultStrength : kChoVarianceDefaultStrength;
    const ChoEmbedResult r = ChoEmbed(m.view(), bits, assignment, o);
    EXPECT_EQ(r.bins_unreached, 0u);
    const TriMeshView marked{ r.xyz.data(), m.num_vertices(), m.tri.data(), m.num_faces() };
    const ChoExtractResult x = ChoExtract(marked, assignment, o);
    ASSERT_EQ(x.soft.size(), 32u);
    for (std::size_t i = 0; i < 32; ++i)
      EXPECT_EQ(x.soft[i] > 0, bits[i] != 0) << i << " soft " << x.soft[i];
    const ParallelFor split = [](std::size_t b, std::size_t e, const auto& body)
    {
      for (std::size_t i = b; i < e; ++i)
        body(i, i + 1);
    };
    EXPECT_EQ(ChoEmbed(m.view(), bits, assignment, o, split).xyz, r.xyz);
  }
}
