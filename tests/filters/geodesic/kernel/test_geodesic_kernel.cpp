// SPDX-License-Identifier: GPL-3.0-or-later
// The geodesic kernels without VTK: embedding and reading, the source search, the private variant's
// regions and record.
#include "formats/mesh_readers.h"
#include "geodesic_private.h"
#include "geodesic_sync.h"
#include "geodesic_watermark.h"
#include "geometry/fast_marching.h"
#include "geometry/histogram_mapping.h"
#include "geometry/triangle_bvh.h"
#include "mesh/vec3.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace meshmark;

TEST(GeodesicKernel, EmbedThenExtractReadsTheBitsFromTheSameSource)
{
  // The kernel alone (no VTK, no moments): the source is the centroid of
  // face 0, wherever the vertices are; 16 strips on 2,562 vertices.
  const TriMesh m = meshmark_test::BumpyEllipsoid(4);
  ASSERT_EQ(m.num_vertices(), 2562u);
  auto onFace0 = [&](const std::vector<double>& xyz)
  { return FaceCentroid(xyz.data(), m.tri.data(), 0); };
  const auto bits = meshmark_test::KeyBits(16, 3);
  const auto assignment = GeodesicStripAssignment("kernel key", 16);
  GeodesicOptions o;
  o.statistic = HistogramStatistic::Variance;
  o.strength = 0.2;
  const GeodesicEmbedResult r = GeodesicEmbed(m.view(), bits, assignment, o, onFace0);
  ASSERT_EQ(r.xyz.size(), m.xyz.size());
  EXPECT_EQ(r.strips_unreached, 0u);
  double moved = 0;
  for (std::size_t i = 0; i < r.xyz.size(); ++i)
    moved = std::max(moved, std::fabs(r.xyz[i] - m.xyz[i]));
  EXPECT_GT(moved, 0.0);
  EXPECT_LT(moved, 0.05); // the ellipsoid's diameter is 2
  const TriMeshView marked{ r.xyz.data(), m.num_vertices(), m.tri.data(), m.num_faces() };
  const GeodesicExtractResult x = GeodesicExtract(marked, onFace0(r.xyz), assignment, o);
  ASSERT_EQ(x.soft.size(), 16u);
  for (std::size_t i = 0; i < 16; ++i)
    EXPECT_EQ(x.soft[i] > 0, bits[i] != 0) << i << " soft " << x.soft[i];
  // The unmarked surface reads its own values: not the bits.
  const GeodesicExtractResult plain = GeodesicExtract(m.view(), onFace0(m.xyz), assignment, o);
  std::size_t agree = 0;
  for (std::size_t i = 0; i < 16; ++i)
    agree += (plain.soft[i] > 0) == (bits[i] != 0);
  EXPECT_LT(agree, 16u);
}

TEST(GeodesicKernel, TheSourceSearchFindsTheEmbeddedSourceFromANearbyOne)
{
  // Embedded from face 0's centroid with 32 strips; read from a point a
  // third of a strip width away, most bits are lost; the compass search
  // from there goes back near the centroid and reads them again, scoring
  // by the magnitudes alone.
  const TriMesh m = meshmark_test::BumpyEllipsoid(4);
  auto onFace0 = [&](const std::vector<double>& xyz)
  { return FaceCentroid(xyz.data(), m.tri.data(), 0); };
  const std::size_t n = 32;
  const auto bits = meshmark_test::KeyBits(n, 7);
  const auto assignment = GeodesicStripAssignment("kernel key", n);
  GeodesicOptions o;
  o.statistic = HistogramStatistic::Variance;
  o.strength = 0.7;
  const GeodesicEmbedResult r = GeodesicEmbed(m.view(), bits, assignment, o, onFace0);
  const TriMeshView marked{ r.xyz.data(), m.num_vertices(), m.tri.data(), m.num_faces() };
  FastMarching fm(marked, o.unfold_obtuse);
  const SurfacePoint truth = onFace0(r.xyz);
  const GeodesicExtractResult atTruth = GeodesicExtract(fm, marked, truth, assignment, o);
  auto errors = [&](const std::vector<double>& soft)
  {
    std::size_t e = 0;
    for (std::size_t i = 0; i < n; ++i)
      e += (soft[i] > 0) != (bits[i] != 0);
    return e;
  };
  ASSERT_EQ(errors(atTruth.soft), 0u);
  // A point off the truth along the face's first edge, on the surface.
  const TriangleBvh bvh(marked);
  const Index* t = m.tri.data();
  const Vec3 a = At(r.xyz.data(), t[0]), b = At(r.xyz.data(), t[1]);
  const Vec3 e = (b - a) * (1.0 / Norm(b - a));
  const Vec3 p{ truth.point[0], truth.point[1], truth.point[2] };
  const Vec3 q = p + e * (0.35 * atTruth.strip_width);
  const ClosestHit h = bvh.Closest(q.data());
  SurfacePoint off;
  off.face = h.face;
  off.point = h.point;
  GeodesicExtractResult atOff = GeodesicExtract(fm, marked, off, assignment, o);
  const std::size_t offErrors = errors(atOff.soft);
  EXPECT_GE(offErrors, 4u);
  auto confidence = [](const std::vector<double>& soft)
  {
    double c = 0;
    for (double v : soft)
      c += std::min(std::fabs(v), 1.0);
    return c;
  };
  SourceSearchOptions so;
  so.max_reads = 64;
  const RefinedReading rr =
    RefineGeodesicSource(fm, marked, bvh, off, atOff, assignment, o, confidence, so);
  EXPECT_GT(rr.moves, 0);
  EXPECT_LE(rr.reads, so.max_reads);
  EXPECT_LT(errors(rr.reading.soft), offErrors / 2) << "from " << offErrors;
  EXPECT_LT(
    Norm(Vec3{ rr.source.point[0], rr.source.point[1], rr.source.point[2] } - p), Norm(q - p));
  EXPECT_GT(rr.score, confidence(atOff.soft));
  // The same search again: the same source and reading.
  const RefinedReading again =
    RefineGeodesicSource(fm, marked, bvh, off, std::move(atOff), assignment, o, confidence, so);
  EXPECT_EQ(again.source.face, rr.source.face);
  EXPECT_EQ(again.source.point, rr.source.point);
  EXPECT_EQ(again.reading.soft, rr.reading.soft);
  // No search: the reading given back as it was.
  so.max_reads = 0;
  GeodesicExtractResult copy = GeodesicExtract(fm, marked, off, assignment, o);
  const std::vector<double> softOff = copy.soft;
  const RefinedReading none =
    RefineGeodesicSource(fm, marked, bvh, off, std::move(copy), assignment, o, confidence, so);
  EXPECT_EQ(none.reads, 0);
  EXPECT_EQ(none.reading.soft, softOff);
}

TEST(GeodesicPrivateKernel, EveryRegionCarriesThePayloadAndTheRecordAuthenticates)
{
  // Two regions on 10,242 vertices, 16 bits each: read back through the
  // record; with one source "cropped away" (moved off the surface) the
  // other region alone still gives every bit.
  const TriMesh m = meshmark_test::BumpyEllipsoid(5);
  const std::size_t n = 16;
  const auto bits = meshmark_test::KeyBits(n, 11);
  const auto assignment = GeodesicStripAssignment("kernel key", n);
  GeodesicOptions o;
  o.statistic = HistogramStatistic::Variance;
  o.strength = 0.7;
  GeodesicPrivateEmbedResult r = GeodesicPrivateEmbed(m.view(), bits, assignment, o, 2);
  ASSERT_EQ(r.record.sources.size(), 2u);
  EXPECT_EQ(r.strips_unreached, 0u);
  EXPECT_EQ(r.bits_unreached, 0u);
  {
    // Moves too short to carry every strip: the strips short are counted
    // over the regions (up to 2 N), the bits short in the regions' mean (at
    // most N, and only where a region's strip is short).
    GeodesicOptions weak = o;
    weak.strength = 0.95;
    weak.max_passes = 1;
    weak.max_iterations = 1;
    weak.max_step = 0.02;
    const GeodesicPrivateEmbedResult w = GeodesicPrivateEmbed(m.view(), bits, assignment, weak, 2);
    EXPECT_GT(w.strips_unreached, 0u);
    EXPECT_LE(w.bits_unreached, n);
    EXPECT_LE(w.bits_unreached, w.strips_unreached);
    EXPECT_GT(w.bits_unreached, 0u);
  }
  std::size_t inRegion[2] = { 0, 0 };
  for (int g : r.region_of)
  {
    ASSERT_GE(g, 0);
    ++inRegion[g];
  }
  EXPECT_GT(inRegion[0], m.num_vertices() / 4);
  EXPECT_GT(inRegion[1], m.num_vertices() / 4);
  const TriMeshView marked{ r.xyz.data(), m.num_vertices(), m.tri.data(), m.num_faces() };
  r.record.reference = MakeRegistrationReference(marked, 64);
  const std::string text = WriteGeodesicRecord(r.record, "kernel key");
  const GeodesicPrivateRecord rec = ReadGeodesicRecord(text, "kernel key");
  EXPECT_EQ(rec.sources, r.record.sources);
  EXPECT_EQ(rec.ranges, r.record.ranges);
  EXPECT_THROW(ReadGeodesicRecord(text, "other key"), InputError);
  std::string edited = text;
  edited.replace(edited.find("\"bits\": 16"), 11, "\"bits\": 17");
  EXPECT_THROW(ReadGeodesicRecord(edited, "kernel key"), InputError);
  EXPECT_THROW(ReadGeodesicRecord(text.substr(0, text.size() / 2), "kernel key"), InputError);
  auto errors = [&](const std::vector<double>& soft)
  {
    std::size_t e = 0;
    for (std::size_t i = 0; i < n; ++i)
      e += (soft[i] > 0) != (bits[i] != 0);
    return e;
  };
  const GeodesicPrivateReading both = GeodesicPrivateRead(marked, rec, assignment, o, 1e-3);
  EXPECT_EQ(both.regions_read, 2u);
  EXPECT_EQ(errors(both.soft), 0u);
  GeodesicPrivateRecord one = rec;
  one.sources[1] = { 10, 10, 10 }; // far off the surface: that region is gone
  const GeodesicPrivateReading half = GeodesicPrivateRead(marked, one, assignment, o, 1e-3);
  EXPECT_EQ(half.regions_read, 1u);
  EXPECT_EQ(errors(half.soft), 0u);
  // The unmarked surface through the same record: not the bits.
  const GeodesicPrivateReading plain = GeodesicPrivateRead(m.view(), rec, assignment, o, 1e-3);
  EXPECT_GT(errors(plain.soft), 0u);
  // Nearest source: ties to the lower one, -1 where none reaches.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(NearestSourceRegions({ { 1, 2, inf }, { 1, 1, inf } }), (std::vector<int>{ 0, 1, -1 }));
}
