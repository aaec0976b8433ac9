// SPDX-License-Identifier: GPL-3.0-or-later
// The surface-private kernel without VTK: read back after a crop, layers, split seams.
#include "formats/mesh_readers.h"
#include "geometry/mesh_geometry.h"
#include "surface_private.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace meshmark;

namespace
{
// meshmark_test::BumpyEllipsoid(5) (10,242 vertices) marked by surface-private at strength
// 0.1, with the registration reference of the marked mesh.
struct MarkedEllipsoid
{
  TriMesh mesh = meshmark_test::BumpyEllipsoid(5);
  std::vector<std::uint8_t> bits;
  SurfacePrivateOptions options;
  SurfacePrivateEmbedResult result;
  MarkedEllipsoid(std::size_t n, unsigned seed, const std::string& key)
    : bits(meshmark_test::KeyBits(n, seed))
  {
    options.strength = 0.1;
    result = SurfacePrivateEmbed(mesh.view(), bits, key, options);
    result.record.reference = MakeRegistrationReference(marked(), 64);
  }
  TriMeshView marked() const
  {
    return { result.xyz.data(), mesh.num_vertices(), mesh.tri.data(), mesh.num_faces() };
  }
  // The marked mesh cut at x > 0: the faces with every corner kept.
  std::vector<Index> HalfFaces() const
  {
    std::vector<Index> kept;
    for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    {
      bool keep = true;
      for (int c = 0; c < 3; ++c)
        keep = keep && result.xyz[3 * static_cast<std::size_t>(mesh.tri[3 * f + c])] <= 0;
      if (keep)
        kept.insert(kept.end(), &mesh.tri[3 * f], &mesh.tri[3 * f] + 3);
    }
    return kept;
  }
};
} // namespace

TEST(SurfacePrivateKernel, ReadsBackExactlyAfterACropAndNotOnTheOriginal)
{
  // 10,242 vertices, 16 bits in 3 patches each: the marked mesh reads every
  // bit at soft +-1; the original through the same record reads 0; with
  // half the surface cut away the patches left still give their bits.
  const std::size_t n = 16;
  const MarkedEllipsoid e(n, 13, "kernel key");
  const TriMesh& m = e.mesh;
  const auto& bits = e.bits;
  const SurfacePrivateOptions& o = e.options;
  const SurfacePrivateEmbedResult& r = e.result;
  ASSERT_EQ(r.record.patches.centres.size(), 3 * n);
  const TriMeshView marked = e.marked();
  // The largest move is the strength, along the normal.
  double largest = 0;
  for (double b : r.bump)
    largest = std::max(largest, std::fabs(b));
  const double diagonal = BoundingBoxDiagonal(m.xyz.data(), m.num_vertices());
  EXPECT_NEAR(largest / diagonal, 0.001, 1e-4);
  EXPECT_LE(largest / diagonal, 0.001 + 1e-12);

  const std::string text = WriteSurfaceRecord(r.record, "kernel key");
  const SurfacePrivateRecord rec = ReadSurfaceRecord(text, "kernel key");
  EXPECT_EQ(rec.patches.centres, r.record.patches.centres);
  EXPECT_EQ(rec.patches.depth, r.record.patches.depth);
  ASSERT_EQ(rec.samples.size(), r.record.samples.size());
  for (std::size_t i = 0; i < rec.samples.size(); ++i)
    ASSERT_NEAR(rec.samples[i], r.record.samples[i], diagonal * 1e-7);
  ASSERT_EQ(rec.templates.size(), 2u);
  EXPECT_THROW(ReadSurfaceRecord(text, "other key"), InputError);
  std::string edited = text;
  edited.replace(edited.find("\"bits\": 16"), 10, "\"bits\": 15");
  EXPECT_THROW(ReadSurfaceRecord(edited, "kernel key"), InputError);
  EXPECT_THROW(ReadSurfaceRecord(text.substr(0, text.size() / 2), "kernel key"), InputError);

  const double offset = 0.01 * diagonal;
  const SurfacePrivateReading read = SurfacePrivateRead(marked, rec, "kernel key", offset);
  EXPECT_EQ(read.patches_read, 3 * n);
  EXPECT_EQ(read.samples_met, rec.samples.size() / 3);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_NEAR(read.soft[i], bits[i] ? 1.0 : -1.0, 1e-3) << i;
  const SurfacePrivateReading plain = SurfacePrivateRead(m.view(), rec, "kernel key", offset);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_LT(std::fabs(plain.soft[i]), 1e-3) << i;
  // Another key reads the same patches with other signs and bits.
  const SurfacePrivateReading other = SurfacePrivateRead(marked, rec, "other key", offset);
  std::size_t agree = 0;
  for (std::size_t i = 0; i < n; ++i)
    agree += (other.soft[i] > 0) == (bits[i] != 0);
  EXPECT_LT(agree, n);

  const std::vector<Index> kept = e.HalfFaces();
  const TriMeshView cut{ r.xyz.data(), m.num_vertices(), kept.data(), kept.size() / 3 };
  const SurfacePrivateReading half = SurfacePrivateRead(cut, rec, "kernel key", offset);
  EXPECT_LT(half.patches_read, 3 * n);
  EXPECT_GT(half.patches_read, n);
  std::size_t read_bits = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (half.soft[i] != 0)
    {
      ++read_bits;
      EXPECT_EQ(half.soft[i] > 0, bits[i] != 0) << i << " soft " << half.soft[i];
    }
  // A bit is lost only when its 3 patches all lie in the half cut away:
  // spread over the surface, at most one here (a plain permutation of the
  // patches loses 1 in 8).
  EXPECT_GE(read_bits, n - 1);
  // Spread: every bit's patches at least a quarter of the diagonal apart,
  // and its worst bit better spread than under a plain key permutation.
  const PatchBits spread = SpreadPatchBits("kernel key", rec.patches, n);
  const PatchBits plainPerm = SurfacePatchBits("kernel key", rec.patches.centres.size(), n);
  double worstSpread = std::numeric_limits<double>::infinity();
  double worstPlain = worstSpread;
  for (std::size_t i = 0; i < n; ++i)
  {
    worstSpread = std::min(worstSpread, ReplicaSeparation(rec.patches, spread, i));
    worstPlain = std::min(worstPlain, ReplicaSeparation(rec.patches, plainPerm, i));
  }
  EXPECT_GT(worstSpread, 0.25 * diagonal);
  EXPECT_GT(worstSpread, worstPlain);
  std::vector<std::size_t> perBit(n, 0);
  for (const std::size_t b : spread.bit)
    ++perBit[b];
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_EQ(perBit[i], 3u) << i;

  // A runner that splits every range gives the same bytes.
  SurfacePrivateOptions split = o;
  split.parallel = [](std::size_t b, std::size_t e, const auto& body)
  {
    for (std::size_t i = e; i > b; --i)
      body(i - 1, i);
  };
  EXPECT_EQ(SurfacePrivateEmbed(m.view(), bits, "kernel key", split).xyz, r.xyz);
  // Too few vertices for one patch of 4 per bit is refused.
  const TriMesh tiny = meshmark_test::BumpyEllipsoid(1);
  ASSERT_LT(tiny.num_vertices(), 4u * 64u);
  EXPECT_THROW(
    SurfacePrivateEmbed(tiny.view(), meshmark_test::KeyBits(64, 1), "kernel key", o), InputError);
}

TEST(SurfacePrivateKernel, LayersOnASmallMeshReadBackAndSurviveACrop)
{
  // 10,242 vertices are too few for 3 x 128 patches of 32: 3 layers of 128
  // patches instead, every vertex carrying three bumps of 1 / sqrt(3) the
  // strength. The joint fit reads every bit back; half the surface cut
  // away loses at most a few (each bit's three patches lie in different
  // layers, spread apart); the original reads 0.
  const std::size_t n = 128;
  const MarkedEllipsoid e(n, 7, "layer key");
  const TriMesh& m = e.mesh;
  const auto& bits = e.bits;
  const SurfacePrivateEmbedResult& r = e.result;
  ASSERT_EQ(r.record.patches.layers, 3u);
  ASSERT_EQ(r.record.patches.centres.size(), 3 * n);
  EXPECT_EQ(r.unreadable_bits, 0u);
  const TriMeshView marked = e.marked();
  const SurfacePrivateRecord rec =
    ReadSurfaceRecord(WriteSurfaceRecord(r.record, "layer key"), "layer key");
  EXPECT_EQ(rec.patches.layers, 3u);
  // Each bit has one patch in each layer.
  const PatchBits pb = SpreadPatchBits("layer key", rec.patches, n);
  for (std::size_t l = 0; l < 3; ++l)
  {
    std::vector<int> seen(n, 0);
    for (std::size_t q = l * n; q < (l + 1) * n; ++q)
      ++seen[pb.bit[q]];
    for (std::size_t i = 0; i < n; ++i)
      ASSERT_EQ(seen[i], 1) << "layer " << l << " bit " << i;
  }
  const double diagonal = BoundingBoxDiagonal(m.xyz.data(), m.num_vertices());
  const double offset = 0.01 * diagonal;
  const SurfacePrivateReading read = SurfacePrivateRead(marked, rec, "layer key", offset);
  EXPECT_EQ(read.patches_read, 3 * n);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_NEAR(read.soft[i], bits[i] ? 1.0 : -1.0, 0.02) << i;
  const SurfacePrivateReading plain = SurfacePrivateRead(m.view(), rec, "layer key", offset);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_LT(std::fabs(plain.soft[i]), 0.02) << i;

  const std::vector<Index> kept = e.HalfFaces();
  const TriMeshView cut{ r.xyz.data(), m.num_vertices(), kept.data(), kept.size() / 3 };
  const SurfacePrivateReading half = SurfacePrivateRead(cut, rec, "layer key", offset);
  EXPECT_LT(half.patches_read, 3 * n);
  std::size_t right = 0, lost = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (half.soft[i] == 0)
      ++lost;
    else
      right += (half.soft[i] > 0) == (bits[i] != 0);
  }
  EXPECT_EQ(right + lost, n);
  EXPECT_LE(lost, n / 16);
}

TEST(SurfacePrivateKernel, SplitSeamsStayClosedAndReadBack)
{
  // A mesh in two pieces that meet at a split seam (as texture seams come):
  // each copy of a seam vertex moves exactly as its original, so the seam
  // does not open, and the mark reads back.
  std::vector<Index> copies;
  const TriMesh m = meshmark_test::SplitAtSeam(meshmark_test::BumpyEllipsoid(4), &copies);
  ASSERT_GT(copies.size(), 20u);
  const std::size_t n = 16;
  const auto bits = meshmark_test::KeyBits(n, 5);
  SurfacePrivateOptions o;
  o.strength = 0.1;
  SurfacePrivateEmbedResult r = SurfacePrivateEmbed(m.view(), bits, "seam key", o);
  const std::size_t first = m.num_vertices() - copies.size();
  std::size_t moved = 0;
  for (std::size_t c = 0; c < copies.size(); ++c)
  {
    const auto v = static_cast<std::size_t>(copies[c]);
    for (std::size_t k = 0; k < 3; ++k)
      ASSERT_EQ(r.xyz[3 * (first + c) + k], r.xyz[3 * v + k]) << "copy of " << v;
    moved += r.xyz[3 * v] != m.xyz[3 * v];
  }
  EXPECT_GT(moved, copies.size() / 2);
  const TriMeshView marked{ r.xyz.data(), m.num_vertices(), m.tri.data(), m.num_faces() };
  r.record.reference = MakeRegistrationReference(marked, 64);
  const SurfacePrivateRecord rec =
    ReadSurfaceRecord(WriteSurfaceRecord(r.record, "seam key"), "seam key");
  const double diagonal = BoundingBoxDiagonal(m.xyz.data(), m.num_vertices());
  const SurfacePrivateReading read = SurfacePrivateRead(marked, rec, "seam key", 0.01 * diagonal);
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_NEAR(read.soft[i], bits[i] ? 1.0 : -1.0, 0.02) << i;
}
