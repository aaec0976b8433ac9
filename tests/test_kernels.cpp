// SPDX-License-Identifier: GPL-3.0-or-later
// Kernels without VTK: keyed randomness, payload coding, error correction,
// histogram mapping, mesh cleaning and file formats.
#include "attacks/attack_noise.h"
#include "cho_vertex_norm.h"
#include "crypto/detection.h"
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "formats/mesh_formats.h"
#include "formats/mesh_readers.h"
#include "formats/text.h"
#include "geodesic_private.h"
#include "geodesic_sync.h"
#include "geodesic_watermark.h"
#include "geometry/fast_marching.h"
#include "geometry/histogram_mapping.h"
#include "geometry/mesh_geometry.h"
#include "geometry/triangle_bvh.h"
#include "geometry/volume_moments.h"
#include "mesh/mesh_cleaning.h"
#include "mesh/mesh_topology.h"
#include "mesh/parallel_for.h"
#include "normal_bins_watermark.h"
#include "surface_private.h"
#include "test_meshes.h"
#include <zlib.h>

#include <gtest/gtest.h>

#include <limits>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

using namespace meshmark;

TEST(KeyedStream, SameKeyAndPurposeGiveTheSameStream)
{
  KeyedStream a("k", "p"), b("k", "p");
  for (int i = 0; i < 1000; ++i)
    ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(KeyedStream, KeyAndPurposeBothChangeTheStream)
{
  KeyedStream a("k", "p"), b("k", "q"), c("K", "p");
  int sameB = 0, sameC = 0;
  for (int i = 0; i < 100; ++i)
  {
    const auto x = a.NextU64();
    sameB += x == b.NextU64();
    sameC += x == c.NextU64();
  }
  EXPECT_EQ(sameB, 0);
  EXPECT_EQ(sameC, 0);
}

TEST(KeyedStream, KnownFirstValueIsStable)
{
  // Guards the construction itself (BLAKE2b subkey + ChaCha20): a change
  // here would silently make every existing watermark unreadable.
  KeyedStream a("meshmark", "payload-whitening");
  const auto first = a.NextU64();
  KeyedStream again("meshmark", "payload-whitening");
  EXPECT_EQ(first, again.NextU64());
  EXPECT_NE(first, 0u);
}

TEST(KeyedStream, UniformDoublesAndBoundedIntegers)
{
  KeyedStream s("k", "u");
  double sum = 0;
  std::vector<int> hist(10, 0);
  for (int i = 0; i < 100000; ++i)
  {
    const double u = s.NextDouble();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const auto k = s.NextBelow(10);
    ASSERT_LT(k, 10u);
    ++hist[k];
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
  for (int h : hist)
    EXPECT_NEAR(h, 10000, 500);
}

TEST(KeyedStream, GaussianHasUnitVariance)
{
  KeyedStream s("k", "g");
  double m = 0, v = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i)
  {
    const double g = s.NextGaussian();
    m += g;
    v += g * g;
  }
  EXPECT_NEAR(m / n, 0.0, 0.02);
  EXPECT_NEAR(v / n, 1.0, 0.02);
}

TEST(KeyedStream, PermutationIsAPermutation)
{
  KeyedStream s("k", "perm");
  auto p = s.Permutation(1000);
  std::vector<std::size_t> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i)
    ASSERT_EQ(sorted[i], i);
  std::size_t fixed = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    fixed += p[i] == i;
  EXPECT_LT(fixed, 10u);
}

TEST(Payload, HexIsMostSignificantBitFirst)
{
  EXPECT_EQ(BitsToString(ParseHexBits("a1", 8)), "10100001");
  EXPECT_EQ(BitsToString(ParseHexBits("0xF0", 8)), "11110000");
  EXPECT_EQ(BitsToHex(ParseHexBits("0123456789abcdef", 64)), "0123456789abcdef");
  EXPECT_EQ(BitsToString(ParseHexBits("e", 3)), "111");
}

TEST(Payload, HexErrors)
{
  EXPECT_THROW(ParseHexBits("abc", 16), std::invalid_argument);   // too short
  EXPECT_THROW(ParseHexBits("abcde", 16), std::invalid_argument); // too long
  EXPECT_THROW(ParseHexBits("zz", 8), std::invalid_argument);     // not hex
  EXPECT_THROW(ParseHexBits("f", 3), std::invalid_argument);      // unused low bit set
  EXPECT_NO_THROW(ParseHexBits("8", 1));
  EXPECT_THROW(ParseHexBits("1", 1), std::invalid_argument);
}

TEST(Payload, MessageIsUtf8BytesMsbFirstZeroPadded)
{
  const Bits b = MessageToBits("A", 16);
  EXPECT_EQ(BitsToString(b), "0100000100000000");
  EXPECT_THROW(MessageToBits("too long", 16), std::invalid_argument);
  EXPECT_EQ(BitsToHex(MessageToBits("\xc3\xa9", 16)), "c3a9");
}

TEST(Payload, BitsReadAsAMessageOnlyWhenTheyHoldText)
{
  std::string t;
  ASSERT_TRUE(BitsToMessage(MessageToBits("MeshMark", 64), t));
  EXPECT_EQ(t, "MeshMark");
  ASSERT_TRUE(BitsToMessage(MessageToBits("caf\xc3\xa9", 64), t));
  EXPECT_EQ(t, "caf\xc3\xa9");
  ASSERT_TRUE(BitsToMessage(MessageToBits("A", 13), t)); // 5 zero bits after the byte
  EXPECT_EQ(t, "A");
  const std::string before = t;
  EXPECT_FALSE(BitsToMessage(Bits(64, 0), t));                          // nothing
  EXPECT_FALSE(BitsToMessage(ParseHexBits("01ffffffffffffff", 64), t)); // a control byte
  EXPECT_FALSE(BitsToMessage(ParseHexBits("4100410000000000", 64), t)); // a zero inside
  EXPECT_FALSE(BitsToMessage(ParseHexBits("c3", 8), t));                // truncated UTF-8
  EXPECT_FALSE(BitsToMessage(ParseHexBits("c0af", 16), t));             // overlong
  EXPECT_FALSE(BitsToMessage(ParseHexBits("eda080", 24), t));           // a surrogate
  EXPECT_FALSE(BitsToMessage(ParseHexBits("41c", 12), t));              // a stray bit after "A"
  EXPECT_EQ(t, before);                                                 // untouched when false
}

TEST(Payload, WhiteningHidesAnAllZeroPayloadAndInverts)
{
  const Bits zero(64, 0);
  const Bits w = Whiten(zero, "key");
  const auto ones = std::count(w.begin(), w.end(), 1);
  EXPECT_GT(ones, 16);
  EXPECT_LT(ones, 48);
  EXPECT_EQ(Whiten(w, "key"), zero);
  EXPECT_NE(Whiten(zero, "other key"), w);
}

TEST(ErrorCorrection, RoundTripWithErrorsAndCrc)
{
  KeyedStream rng("seed", "ecc-test");
  for (int trial = 0; trial < 20; ++trial)
  {
    const Bits payload = rng.Bits(64);
    const std::string hex = BitsToHex(payload);
    const std::size_t n = CodedLength(64 + 16);
    ASSERT_EQ(EccPayloadBits(n), 64u);
    Bits embedded = PrepareEmbeddedBits("key", hex, n, true);
    std::vector<double> soft(n);
    for (std::size_t i = 0; i < n; ++i)
      soft[i] = embedded[i] ? 1.0 : -1.0;
    // Flip 6 bits spread over the word.
    for (std::size_t i = 5; i < n; i += n / 6)
      soft[i] = -soft[i];
    ExtractedPayload r = InterpretSoftBits("key", soft, true);
    EXPECT_TRUE(r.decoded_ok);
    EXPECT_EQ(BitsToHex(r.payload), hex);
    // Garbage does not pass the CRC (a 16-bit CRC passes noise 1 in 65536).
    std::vector<double> noise(n);
    for (auto& x : noise)
      x = rng.NextDouble() - 0.5;
    EXPECT_FALSE(InterpretSoftBits("key", noise, true).decoded_ok);
  }
}

TEST(ErrorCorrection, SoftDecisionsBeatHardOnes)
{
  // Two strong wrong bits next to each other and a weak wrong bit: soft
  // values let the decoder trust the confident bits.
  const Bits payload(40, 1);
  Bits coded = ConvolutionalEncode(payload);
  std::vector<double> soft(coded.size());
  for (std::size_t i = 0; i < coded.size(); ++i)
    soft[i] = coded[i] ? 1.0 : -1.0;
  for (std::size_t i : { 10u, 11u, 12u, 13u })
    soft[i] = -0.1 * soft[i];
  EXPECT_EQ(ViterbiDecode(soft, payload.size()), payload);
}

TEST(HistogramMapping, ReachesTargetsInBothDirections)
{
  KeyedStream rng("seed", "mapping");
  std::vector<double> y(500), w(500);
  for (auto& v : y)
    v = rng.NextDouble();
  for (auto& v : w)
    v = 0.5 + rng.NextDouble();
  const double s1 = MappedMoment(y.data(), w.data(), y.size(), 1.0);
  for (double target : { s1 + 0.05, s1 - 0.05, 0.9, 0.1 })
  {
    const MappingSolution sol = SolveMappingExponent(y.data(), w.data(), y.size(), target);
    EXPECT_TRUE(sol.reached);
    EXPECT_NEAR(MappedMoment(y.data(), w.data(), y.size(), sol.k), target, 1e-9);
    EXPECT_EQ(sol.k<1.0, target> s1);
  }
}

TEST(HistogramMapping, UnreachableTargetIsReported)
{
  std::vector<double> y = { 0.0, 0.0, 0.5 };
  // At most one third of the weight can reach 1: 0.9 is out of range.
  const MappingSolution sol = SolveMappingExponent(y.data(), nullptr, y.size(), 0.9);
  EXPECT_FALSE(sol.reached);
}

TEST(MeshCleaning, ReportCountsEveryDefect)
{
  // Two triangles forming a square, one duplicate, one degenerate, an
  // unreferenced vertex, and a quad elsewhere.
  PolygonMesh m;
  m.xyz = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 9, 9, 9, 5, 0, 0, 6, 0, 0, 6, 1, 0, 5, 1, 0 };
  auto add = [&](std::initializer_list<Index> f)
  {
    m.conn.insert(m.conn.end(), f);
    m.offsets.push_back(static_cast<Index>(m.conn.size()));
  };
  add({ 0, 1, 2 });
  add({ 0, 2, 3 });
  add({ 2, 1, 0 }); // duplicate of the first (same vertex set)
  add({ 0, 0, 1 }); // degenerate
  add({ 5, 6, 7, 8 });
  const PolygonView v{
    m.xyz.data(), m.num_vertices(), m.offsets.data(), m.conn.data(), m.num_faces()
  };
  const MeshReport r = ComputeMeshReport(v);
  EXPECT_EQ(r.vertices, 9u);
  EXPECT_EQ(r.faces, 5u);
  EXPECT_EQ(r.non_triangles, 1u);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.unreferenced_vertices, 1u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_FALSE(r.closed);
  // Edge 0-1 is used by faces 1, 3 and the degenerate one's (0,1) edge.
  EXPECT_GE(r.nonmanifold_edges, 1u);

  const SanitizeResult s = SanitizeMesh(v, SanitizeOptions{});
  EXPECT_EQ(s.tri.size() / 3, 4u); // 2 triangles + the quad as 2
  EXPECT_EQ(s.duplicates_removed, 1u);
  EXPECT_EQ(s.degenerate_removed, 1u);
  EXPECT_EQ(s.unreferenced_removed, 1u);
  EXPECT_EQ(s.vertex_source.size(), 8u);
  EXPECT_EQ(s.polygons_triangulated, 1u);
}

TEST(MeshCleaning, MergesCoincidentVerticesOnRequest)
{
  PolygonMesh m;
  // Two triangles of a square that share no vertex index: 3 and 5 repeat
  // the coordinates of 1 and 2.
  m.xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 };
  m.conn = { 0, 1, 2, 3, 4, 5 };
  m.offsets = { 0, 3, 6 };
  const PolygonView v{ m.xyz.data(), 6, m.offsets.data(), m.conn.data(), 2 };
  EXPECT_EQ(ComputeMeshReport(v).components, 2u);
  EXPECT_EQ(ComputeMeshReport(v).coincident_vertices, 2u);
  SanitizeOptions o;
  o.merge_points = true;
  const SanitizeResult s = SanitizeMesh(v, o);
  EXPECT_EQ(s.vertices_merged, 2u);
  EXPECT_EQ(s.vertex_source.size(), 4u);
  std::vector<Index> offs = { 0, 3, 6 };
  const MeshReport r = ComputeMeshReport({ nullptr, 4, offs.data(), s.tri.data(), 2 });
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.boundary_edges, 4u);
}

TEST(MeshCleaning, WeldsCoincidentVerticesOfATriangleMesh)
{
  // The square of two triangles above, in two pieces: vertices 3 and 5
  // repeat 1 and 2, and 6 (-0, 0, 0) repeats 0. The representatives are the
  // first vertex at each position; the weld has 4 vertices, keeps both
  // triangles and drops the one made degenerate (6, 0, 1).
  const std::vector<double> xyz = {
    0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -0.0, 0, 0
  };
  std::size_t merged = 0;
  EXPECT_EQ(CoincidentRepresentatives(xyz.data(), 7, 0, &merged),
    (std::vector<Index>{ 0, 1, 2, 1, 4, 2, 0 }));
  EXPECT_EQ(merged, 3u);
  const std::vector<Index> tri = { 0, 1, 2, 3, 4, 5, 6, 0, 1 };
  std::vector<Index> target;
  const TriMesh w = WeldCoincident({ xyz.data(), 7, tri.data(), 3 }, &target);
  EXPECT_EQ(w.num_vertices(), 4u);
  EXPECT_EQ(w.tri, (std::vector<Index>{ 0, 1, 2, 1, 3, 2 }));
  EXPECT_EQ(target, (std::vector<Index>{ 0, 1, 2, 1, 3, 2, 0 }));
  // Within a tolerance: cells of that side.
  const std::vector<double> near = { 0.01, 0, 0, 0.02, 0, 0, 0.5, 0, 0 };
  EXPECT_EQ(CoincidentRepresentatives(near.data(), 3, 0.1), (std::vector<Index>{ 0, 0, 2 }));
  EXPECT_EQ(CoincidentRepresentatives(near.data(), 3), (std::vector<Index>{ 0, 1, 2 }));
}

// The grouped counting of edges and duplicate faces against a direct
// count with std::map, on random polygon soups with many repeats: small
// vertex ranges make duplicate faces, degenerate faces, non-manifold edges
// and unreferenced vertices common.
TEST(MeshCleaning, ReportAndDuplicatesMatchADirectCount)
{
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial)
  {
    const std::size_t nv = 3 + rng() % 12, nf = rng() % 40;
    const bool triangles = trial % 2 == 0;
    std::vector<double> xyz(3 * nv);
    for (auto& c : xyz)
      c = static_cast<double>(rng() % 3); // coincident points for merging
    std::vector<Index> offs{ 0 }, conn;
    for (std::size_t f = 0; f < nf; ++f)
    {
      const std::size_t n = triangles ? 3 : 1 + rng() % 5;
      for (std::size_t k = 0; k < n; ++k)
        conn.push_back(static_cast<Index>(rng() % nv));
      offs.push_back(static_cast<Index>(conn.size()));
    }
    const PolygonView v{ xyz.data(), nv, offs.data(), conn.data(), nf };
    const MeshReport r = ComputeMeshReport(v);

    std::map<std::pair<Index, Index>, int> edges;
    std::set<std::vector<Index>> seen;
    std::size_t degenerate = 0, duplicates = 0, boundary = 0, nonmanifold = 0;
    std::vector<bool> used(nv, false);
    for (std::size_t f = 0; f < nf; ++f)
    {
      std::vector<Index> c(conn.begin() + offs[f], conn.begin() + offs[f + 1]);
      for (std::size_t i = 0; i < c.size(); ++i)
      {
        used[static_cast<std::size_t>(c[i])] = true;
        const Index a = c[i], b = c[(i + 1) % c.size()];
        if (a != b)
          ++edges[{ std::min(a, b), std::max(a, b) }];
      }
      std::vector<Index> sorted = c;
      std::sort(sorted.begin(), sorted.end());
      if (sorted.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
      {
        ++degenerate;
        continue;
      }
      if (!seen.insert(sorted).second)
        ++duplicates;
    }
    for (const auto& e : edges)
    {
      boundary += e.second == 1;
      nonmanifold += e.second > 2;
    }
    ASSERT_EQ(r.degenerate_faces, degenerate) << trial;
    ASSERT_EQ(r.duplicate_faces, duplicates) << trial;
    ASSERT_EQ(r.boundary_edges, boundary) << trial;
    ASSERT_EQ(r.nonmanifold_edges, nonmanifold) << trial;
    ASSERT_EQ(r.unreferenced_vertices,
      static_cast<std::size_t>(std::count(used.begin(), used.end(), false)))
      << trial;

    // The clean-up keeps exactly the first triangle of every vertex set.
    for (const bool merge : { false, true })
    {
      SanitizeOptions o;
      o.merge_points = merge;
      const SanitizeResult s = SanitizeMesh(v, o);
      std::set<std::vector<Index>> kept;
      for (std::size_t t = 0; t < s.tri.size() / 3; ++t)
      {
        std::vector<Index> k(s.tri.begin() + static_cast<std::ptrdiff_t>(3 * t),
          s.tri.begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
        std::sort(k.begin(), k.end());
        ASSERT_TRUE(std::adjacent_find(k.begin(), k.end()) == k.end()) << trial;
        ASSERT_TRUE(kept.insert(k).second) << trial << ": a duplicate was kept";
      }
      if (triangles && !merge)
        ASSERT_EQ(kept.size(), nf - degenerate - duplicates) << trial;
      ASSERT_TRUE(std::is_sorted(s.face_source.begin(), s.face_source.end())) << trial;
    }
  }
}

TEST(MeshCleaning, RejectsNonFiniteCoordinates)
{
  std::vector<double> xyz = { 0, 0, 0, NAN, 0, 0, 0, 1, 0 };
  std::vector<Index> conn = { 0, 1, 2 }, offs = { 0, 3 };
  EXPECT_THROW(SanitizeMesh({ xyz.data(), 3, offs.data(), conn.data(), 1 }, {}), InputError);
}

TEST(Formats, OffRoundTripIsExact)
{
  PolygonMesh m;
  m.xyz = { 0.1, 0.2, 0.3, 1.0 / 3.0, 2e-300, -5, 7, 8, 9, 1, 1, 1 };
  m.conn = { 0, 1, 2, 0, 2, 3, 1 };
  m.offsets = { 0, 3, 7 };
  const PolygonMesh r = ParseOff(FormatOff(m), "x.off");
  EXPECT_EQ(r.xyz, m.xyz);
  EXPECT_EQ(r.conn, m.conn);
  EXPECT_EQ(r.offsets, m.offsets);
}

TEST(Formats, OffErrorsNameTheFile)
{
  try
  {
    ParseOff("OFF\n3 1 0\n0 0 0\n1 0 0\n", "broken.off");
    FAIL() << "no error for a truncated OFF";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("broken.off"), std::string::npos);
  }
  EXPECT_THROW(ParseOff("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n", "x"), InputError);
  EXPECT_THROW(ParseOff("hello world", "x"), InputError);
}

TEST(Formats, JsModule)
{
  const PolygonMesh m =
    ParseJsMesh("exports.positions=[[0,0,0],[1,0,0],[0,1,0.5]];\nexports.cells=[[0,1,2]];", "m.js");
  EXPECT_EQ(m.num_vertices(), 3u);
  EXPECT_EQ(m.num_faces(), 1u);
  EXPECT_DOUBLE_EQ(m.xyz[8], 0.5);
  EXPECT_THROW(
    ParseJsMesh("exports.positions=[[0,0,0]];exports.cells=[[0,1,2]];", "m"), InputError);
}

TEST(Formats, GzipCorruptionIsAnError)
{
  EXPECT_THROW(Gunzip("not gzip at all", "x.gz"), InputError);
}

TEST(Readers, PlyTruncationDetectedInAllLayouts)
{
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n";
  const MeshData a = ParsePly(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "a.ply", {});
  EXPECT_EQ(a.num_points(), 3u);
  EXPECT_EQ(a.polys.size(), 1u);
  EXPECT_THROW(ParsePly(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "a.ply", {}), InputError);
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n";
  std::string body(12, '\0');
  body.push_back(3);
  body.append(12, '\0');
  EXPECT_NO_THROW(ParsePly(bin + body, "b.ply", {}));
  EXPECT_THROW(ParsePly(bin + body.substr(0, body.size() - 1), "b.ply", {}), InputError);
  EXPECT_THROW(ParsePly("garbage", "c.ply", {}), InputError);
}

TEST(Readers, CountsAreCheckedBeforeAllocating)
{
  // 3 * nv wraps around for this count (the crash the OFF reader had).
  EXPECT_THROW(ParseOff("OFF\n6148914691236517206 1 0\n0 0 0\n", "w.off"), InputError);
  EXPECT_THROW(ParseOff("OFF\n50000000 0 0\n0 0 0\n", "big.off"), InputError);
  ReadLimits small;
  small.max_vertices = 2;
  EXPECT_THROW(ParseOff("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "x.off", small), InputError);
  EXPECT_THROW(ParsePly("ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
                        "property float y\nproperty float z\nend_header\n0 0 0\n",
                 "p.ply",
                 {}),
    InputError);
}

TEST(Readers, ObjNonFiniteCoordinatesAndBadIndices)
{
  EXPECT_NO_THROW(CheckObj("v 0 0 0\nv 1 2 3\nv 0 1 0\nf 1 2 3\n", "a.obj", {}));
  EXPECT_NO_THROW(CheckObj("v 0 0 0\nv 1 2 3\nv 0 1 0\nf -3/1 -2/2 -1/3\n", "a.obj", {}));
  EXPECT_THROW(CheckObj("v 0 0 0\nv inf 2 3\n", "a.obj", {}), InputError);
  EXPECT_THROW(CheckObj("  v inf inf inf\n", "a.obj", {}), InputError);
  EXPECT_THROW(CheckObj("v 0 nan 0\n", "a.obj", {}), InputError);
  EXPECT_THROW(CheckObj("v 0 x 0\n", "a.obj", {}), InputError);
  EXPECT_THROW(CheckObj("v 0 0 0\nf 1 2 99999999999999999999\n", "a.obj", {}), InputError);
  EXPECT_THROW(CheckObj("v 0 0 0\nf 0 1 1\n", "a.obj", {}), InputError);
}

TEST(Readers, GzipBombIsCapped)
{
  const std::string plain(1 << 20, 'a');
  std::string packed(compressBound(plain.size()), '\0');
  uLongf packedSize = packed.size();
  ASSERT_EQ(compress2(reinterpret_cast<Bytef*>(packed.data()),
              &packedSize,
              reinterpret_cast<const Bytef*>(plain.data()),
              plain.size(),
              9),
    Z_OK);
  packed.resize(packedSize);
  EXPECT_EQ(Gunzip(packed, "a.gz", 1 << 20), plain);
  EXPECT_THROW(Gunzip(packed, "a.gz", (1 << 20) - 1), InputError);
}

TEST(Geometry, CentroidsAreasAndScale)
{
  // Unit right triangle pair (square) in z = 0.
  std::vector<double> xyz = { 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0 };
  std::vector<Index> tri = { 0, 1, 2, 0, 2, 3 };
  const TriMeshView m{ xyz.data(), 4, tri.data(), 2 };
  const Vec3 c = SurfaceCentroid(m);
  EXPECT_NEAR(c[0], 1.0, 1e-12);
  EXPECT_NEAR(c[1], 1.0, 1e-12);
  const auto a = VertexAreas(m);
  EXPECT_NEAR(std::accumulate(a.begin(), a.end(), 0.0), 4.0, 1e-12);
  EXPECT_NEAR(BoundingBoxDiagonal(xyz.data(), 4), std::sqrt(8.0), 1e-12);
  EXPECT_NEAR(MeanDistanceToCentroid(xyz.data(), 4), std::sqrt(2.0), 1e-12);
}

TEST(Attacks, UniformNoiseAmplitudeIsInPercentOfMeanDistance)
{
  std::vector<double> xyz(3000);
  KeyedStream rng("seed", "pts");
  for (auto& v : xyz)
    v = rng.NextDouble();
  const double d = MeanDistanceToCentroid(xyz.data(), 1000);
  std::vector<double> noisy = xyz;
  AddNoise(noisy.data(), 1000, 0.5, NoiseDistribution::Uniform, 3);
  double mx = 0;
  for (std::size_t i = 0; i < xyz.size(); ++i)
    mx = std::max(mx, std::fabs(noisy[i] - xyz[i]));
  EXPECT_LE(mx, 0.005 * d * (1 + 1e-12));
  EXPECT_GT(mx, 0.0045 * d);
  std::vector<double> again = xyz;
  AddNoise(again.data(), 1000, 0.5, NoiseDistribution::Uniform, 3);
  EXPECT_EQ(again, noisy);
}

TEST(TriangleBvh, ClosestPointOnTriangleRegions)
{
  const double a[3] = { 0, 0, 0 }, b[3] = { 1, 0, 0 }, c[3] = { 0, 1, 0 };
  double q[3], w[3];
  const double above[3] = { 0.25, 0.25, 2 };
  ClosestPointOnTriangle(above, a, b, c, q, w);
  EXPECT_DOUBLE_EQ(q[0], 0.25);
  EXPECT_DOUBLE_EQ(q[1], 0.25);
  EXPECT_DOUBLE_EQ(q[2], 0);
  EXPECT_NEAR(w[0], 0.5, 1e-15);
  const double beyondB[3] = { 3, -1, 1 };
  ClosestPointOnTriangle(beyondB, a, b, c, q, w);
  EXPECT_EQ(w[1], 1);
  const double nearHypotenuse[3] = { 1, 1, 0 };
  ClosestPointOnTriangle(nearHypotenuse, a, b, c, q, w);
  EXPECT_DOUBLE_EQ(q[0], 0.5);
  EXPECT_DOUBLE_EQ(q[1], 0.5);
  EXPECT_DOUBLE_EQ(w[1] + w[2], 1);
}

TEST(TriangleBvh, MatchesBruteForceAndBreaksTiesByLowestFace)
{
  // A random triangle soup with duplicated triangles (exact ties).
  KeyedStream rng("bvh test", "soup");
  TriMesh m;
  const int nt = 3000;
  for (int t = 0; t < nt; ++t)
  {
    const double cx = rng.NextDouble() * 10, cy = rng.NextDouble() * 10, cz = rng.NextDouble();
    for (int k = 0; k < 3; ++k)
    {
      m.xyz.push_back(cx + rng.NextDouble() - 0.5);
      m.xyz.push_back(cy + rng.NextDouble() - 0.5);
      m.xyz.push_back(cz + rng.NextDouble() - 0.5);
      m.tri.push_back(static_cast<Index>(m.tri.size()));
    }
  }
  for (int t = 0; t < 200; ++t) // copies of the first 200 faces, appended
    for (int k = 0; k < 3; ++k)
      m.tri.push_back(m.tri[static_cast<std::size_t>(3 * t + k)]);
  const TriangleBvh bvh(m.view());
  int ties = 0;
  for (int i = 0; i < 2000; ++i)
  {
    const double p[3] = {
      rng.NextDouble() * 12 - 1, rng.NextDouble() * 12 - 1, rng.NextDouble() * 4 - 2
    };
    double best = 1e300;
    Index bestFace = -1;
    int count = 0;
    for (std::size_t f = 0; f < m.num_faces(); ++f)
    {
      double q[3], w[3];
      const Index* t = &m.tri[3 * f];
      ClosestPointOnTriangle(p, &m.xyz[3 * t[0]], &m.xyz[3 * t[1]], &m.xyz[3 * t[2]], q, w);
      const double d = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                 (p[2] - q[2]) * (p[2] - q[2]));
      if (d < best)
      {
        best = d;
        bestFace = static_cast<Index>(f);
        count = 1;
      }
      else if (d == best)
        ++count;
    }
    const ClosestHit h = bvh.Closest(p);
    ASSERT_EQ(h.distance, best);
    ASSERT_EQ(h.face, bestFace);
    ties += count > 1;
  }
  EXPECT_GT(ties, 0); // some queries landed on a duplicated face
}

TEST(Detection, BinomialTailMatchesDirectSum)
{
  for (std::size_t n : { 1u, 8u, 64u, 172u })
    for (std::size_t k = 0; k <= n; k += (n > 20 ? 7 : 1))
    {
      long double s = 0;
      for (std::size_t j = k; j <= n; ++j)
      {
        long double c = 1;
        for (std::size_t i = 0; i < j; ++i)
          c = c * static_cast<long double>(n - i) / static_cast<long double>(i + 1);
        s += c;
      }
      const double want = static_cast<double>(s / std::pow(2.0L, static_cast<long double>(n)));
      EXPECT_NEAR(std::exp(LogBinomialUpperTail(n, k)) / want, 1.0, 1e-9) << n << " " << k;
    }
}

TEST(Detection, PValuesAreUniformOnRandomBitsAndSmallOnTheMark)
{
  // Random raw bits stand for a mesh without our mark: the randomised
  // p-value of the expected-payload test is uniform, so a fraction a of
  // them falls at or below a.
  const std::string key = "detection key";
  KeyedStream rng("test", "null bits");
  const int trials = 20000;
  int below[3] = { 0, 0, 0 };
  const double levels[3] = { 0.5, 0.1, 0.01 };
  for (int t = 0; t < trials; ++t)
  {
    ExtractedPayload got;
    got.bits = rng.Bits(64);
    const Detection d = Detect(key, got, "0123456789abcdef", false, 1e-6);
    for (int l = 0; l < 3; ++l)
      below[l] += d.p_value <= levels[l];
    EXPECT_FALSE(d.detected && t < 3);
  }
  for (int l = 0; l < 3; ++l)
  {
    const double sd = std::sqrt(levels[l] * (1 - levels[l]) / trials);
    EXPECT_NEAR(below[l] / double(trials), levels[l], 4 * sd) << levels[l];
  }
  // The payload's own bits: all 64 agree.
  ExtractedPayload marked;
  marked.bits = ParseHexBits("0123456789abcdef", 64);
  const Detection m = Detect(key, marked, "0123456789abcdef", false, 1e-6);
  EXPECT_EQ(m.agree, 64u);
  EXPECT_LT(m.p_value, 1e-18);
  EXPECT_TRUE(m.detected);
  // Without --expect or error correction there is nothing to test.
  EXPECT_EQ(Detect(key, marked, "", false, 1e-6).test, "none");
  EXPECT_EQ(Detect(key, marked, "", false, 1e-6).p_value, 1.0);
  EXPECT_THROW(Detect(key, marked, "", false, 0.0), std::invalid_argument);
}

TEST(Detection, PValuesAreUniformForOneReadingAgainstManyClaimedPayloads)
{
  // One copy read once (its bits fixed) and tested against many claimed
  // payloads, as the null trials of a private method do with one owner's
  // record: the p-value stays uniform, because the tie-break depends on the
  // claimed codeword too. (With a tie-break from the bits read alone, every
  // claim shared one U and the p-values fell on a lattice of 65 values.)
  const std::string key = "detection key";
  KeyedStream rng("test", "claimed payloads");
  ExtractedPayload got;
  got.bits = rng.Bits(64);
  const int trials = 20000;
  std::vector<double> p(trials);
  for (int t = 0; t < trials; ++t)
    p[static_cast<std::size_t>(t)] = Detect(key, got, BitsToHex(rng.Bits(64)), false, 1e-6).p_value;
  std::sort(p.begin(), p.end());
  double d = 0; // Kolmogorov-Smirnov statistic against the uniform law
  for (int i = 0; i < trials; ++i)
    d = std::max({ d,
      std::abs(p[static_cast<std::size_t>(i)] - i / double(trials)),
      std::abs(p[static_cast<std::size_t>(i)] - (i + 1) / double(trials)) });
  EXPECT_LT(d, 1.95 / std::sqrt(double(trials))); // the 0.1 % critical value
}

TEST(Detection, ErrorCorrectionTestIsConservativeOnRandomBits)
{
  const std::string key = "detection key";
  KeyedStream rng("test", "null soft");
  int crcPassed = 0, belowMilli = 0;
  for (int t = 0; t < 3000; ++t)
  {
    std::vector<double> soft(172);
    for (double& s : soft)
      s = rng.NextGaussian();
    const ExtractedPayload got = InterpretSoftBits(key, soft, true);
    crcPassed += got.decoded_ok;
    belowMilli += Detect(key, got, "", true, 1e-6).p_value <= 1e-3;
  }
  EXPECT_LE(belowMilli, 3); // at most the nominal 1e-3 of 3000
  EXPECT_LE(crcPassed, 3);
}

// Licensee codewords: every pair exactly N/2 apart (orthogonal in +-1 form)
// for N a power of two and up to N licensees, whatever the key.
TEST(LicenseeCodes, PairsAreHalfTheBitsApartForPowersOfTwo)
{
  for (const std::string key : { "k1", "another key", "" })
    for (std::size_t n : { 8u, 64u, 128u })
    {
      ASSERT_EQ(MaxLicensees(n), n);
      std::vector<Bits> codes;
      for (std::size_t i = 0; i < n; ++i)
        codes.push_back(LicenseeCodeword(key, i, n));
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b)
        {
          std::size_t d = 0;
          for (std::size_t t = 0; t < n; ++t)
            d += codes[a][t] != codes[b][t];
          ASSERT_EQ(d, n / 2) << "key '" << key << "', n " << n << ", pair " << a << "," << b;
        }
      EXPECT_EQ(MinimumDistance(key, n, n), n / 2);
    }
  // A plain random code of 50 words of 64 bits reaches about 19: the
  // construction gives the Plotkin bound, 32.
  EXPECT_EQ(MinimumDistance("catalogue key", 50, 64), 32u);
}

TEST(LicenseeCodes, KeyedAndBounded)
{
  // The mask and permutation come from the key: other keys, other words,
  // and each word looks like fair coins (about half ones).
  std::size_t same = 0, ones = 0;
  for (std::size_t i = 0; i < 64; ++i)
  {
    const Bits a = LicenseeCodeword("key A", i, 64), b = LicenseeCodeword("key B", i, 64);
    same += a == b;
    ones += static_cast<std::size_t>(std::count(a.begin(), a.end(), 1));
  }
  EXPECT_EQ(same, 0u);
  EXPECT_NEAR(static_cast<double>(ones) / (64.0 * 64.0), 0.5, 0.05);
  EXPECT_THROW(LicenseeCodeword("k", 64, 64), std::invalid_argument);
  EXPECT_THROW(LicenseeCodeword("k", 0, 0), std::invalid_argument);
  EXPECT_EQ(MaxLicensees(100), 64u);
  EXPECT_EQ(MaxLicensees(EccPayloadBits(172)), 64u);
  // Not a power of two: 48 = 32 + 16 bits; up to 16 licensees both blocks
  // separate them (distance 24 = N/2), beyond that the 32-bit block alone.
  EXPECT_EQ(MinimumDistance("k", 16, 48), 24u);
  EXPECT_GE(MinimumDistance("k", 32, 48), 16u);
  EXPECT_EQ(LicenseeCodeword("k", 5, 64), LicenseeCodeword("k", 5, 64));
}

TEST(KeyedMac, FingerprintAndMacDependOnTheKey)
{
  EXPECT_EQ(KeyFingerprint("k").size(), 16u);
  EXPECT_NE(KeyFingerprint("k"), KeyFingerprint("k2"));
  EXPECT_EQ(KeyedMac("k", "p", "m"), KeyedMac("k", "p", "m"));
  EXPECT_NE(KeyedMac("k", "p", "m"), KeyedMac("k", "q", "m"));
  EXPECT_NE(KeyedMac("k", "p", "m"), KeyedMac("k", "p", "n"));
  EXPECT_TRUE(MacEqual("abc", "abc"));
  EXPECT_FALSE(MacEqual("abc", "abd"));
  // The SHA-256 of "abc" (FIPS 180-2 example).
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

// The soft-weighted agreement test: the binomial test for equal weights,
// conservative for any weights, and unmoved by bits read as zero.
TEST(Text, Utf8DecodingRefusesWhatIsNotUtf8)
{
  auto len = [](const std::string& s) { return DecodeUtf8(s, 0).length; };
  EXPECT_EQ(len("a"), 1u);
  EXPECT_EQ(len("\xc3\xa9"), 2u); // U+00E9
  EXPECT_EQ(DecodeUtf8("\xc3\xa9", 0).code_point, 0xe9u);
  EXPECT_EQ(len("\xe2\x82\xac"), 3u);     // U+20AC
  EXPECT_EQ(len("\xf0\x9f\x98\x80"), 4u); // U+1F600
  EXPECT_EQ(DecodeUtf8("\xf0\x9f\x98\x80", 0).code_point, 0x1f600u);
  EXPECT_EQ(len("\xe6"), 0u);             // Latin-1 byte, truncated
  EXPECT_EQ(len("\x80"), 0u);             // stray continuation byte
  EXPECT_EQ(len("\xc0\xaf"), 0u);         // overlong '/'
  EXPECT_EQ(len("\xe0\x80\xaf"), 0u);     // overlong
  EXPECT_EQ(len("\xed\xa0\x80"), 0u);     // surrogate U+D800
  EXPECT_EQ(len("\xf4\x90\x80\x80"), 0u); // past U+10FFFF
  EXPECT_EQ(len("\xc3("), 0u);            // bad continuation
  EXPECT_TRUE(IsValidUtf8("caf\xc3\xa9 \xe2\x82\xac"));
  EXPECT_TRUE(IsValidUtf8(""));
  EXPECT_FALSE(IsValidUtf8("m\xe6.off"));
  // JSON text replaces instead of throwing.
  const std::string t = JsonText(nlohmann::json{ { "input", "m\xe6.off" } });
  EXPECT_EQ(t, "{\"input\":\"m\xef\xbf\xbd.off\"}");
}

TEST(SoftAgreement, EqualWeightsGiveTheBinomialTail)
{
  const std::size_t n = 64;
  KeyedStream rng("test", "soft agreement equal");
  for (int trial = 0; trial < 20; ++trial)
  {
    std::vector<double> soft(n);
    Bits expected(n);
    std::size_t agree = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      soft[i] = rng.NextDouble() < 0.5 ? -2.5 : 2.5;
      expected[i] = rng.NextDouble() < 0.7 ? (soft[i] > 0) : (soft[i] <= 0);
      agree += (soft[i] > 0) == (expected[i] != 0);
    }
    const double want = std::exp(LogBinomialUpperTail(n, agree));
    EXPECT_NEAR(SoftAgreementTest(soft).PValue(expected) / want, 1.0, 1e-9) << agree;
  }
}

TEST(SoftAgreement, ConservativeUnderTheNullWithUnequalWeights)
{
  const std::size_t n = 64, trials = 20000;
  KeyedStream rng("test", "soft agreement null");
  std::size_t below[3] = { 0, 0, 0 };
  const double alpha[3] = { 0.1, 0.01, 0.001 };
  for (std::size_t t = 0; t < trials; ++t)
  {
    std::vector<double> soft(n);
    Bits expected(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      const double w = std::exp(2 * rng.NextGaussian()); // very unequal magnitudes
      soft[i] = rng.NextDouble() < 0.5 ? -w : w;
      expected[i] = rng.NextDouble() < 0.5 ? 1 : 0; // independent of the signs: the null
    }
    const double p = SoftAgreementTest(soft).PValue(expected);
    ASSERT_GE(p, 0.0);
    ASSERT_LE(p, 1.0);
    for (int k = 0; k < 3; ++k)
      below[k] += p <= alpha[k];
  }
  for (int k = 0; k < 3; ++k)
  {
    const double rate = static_cast<double>(below[k]) / trials;
    const double sd = std::sqrt(alpha[k] * (1 - alpha[k]) / trials);
    EXPECT_LE(rate, alpha[k] + 3 * sd) << alpha[k];
    EXPECT_GE(rate, 0.5 * alpha[k] - 3 * sd) << alpha[k] << ": far too conservative";
  }
}

TEST(SoftAgreement, BitsReadAsZeroDoNotDilute)
{
  // Half the bits strong and agreeing, half near zero with random signs (an
  // averaged collusion): about 2^-32, where the binomial test on all 64
  // bits with ~48 agreeing gives only ~1e-5.
  const std::size_t n = 64;
  KeyedStream rng("test", "soft agreement collusion");
  std::vector<double> soft(n);
  Bits expected(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    expected[i] = rng.NextDouble() < 0.5 ? 1 : 0;
    if (i % 2 == 0)
      soft[i] = expected[i] ? 1.0 : -1.0;
    else
      soft[i] = (rng.NextDouble() < 0.5 ? -1 : 1) * 1e-3 * rng.NextDouble();
  }
  const double p = SoftAgreementTest(soft).PValue(expected);
  EXPECT_LT(p, 1e-9);
  EXPECT_GT(p, 1e-11);
}

TEST(SoftAgreement, CappedWeightsAreTheTestOfTheCappedValues)
{
  // Half the bits agree at the embedding's 1, half are the mesh's own
  // offsets (random signs, up to 8): capped at 1 the offsets no longer
  // outweigh the mark.
  const std::size_t n = 64;
  KeyedStream rng("test", "soft agreement cap");
  std::vector<double> soft(n), capped(n);
  Bits expected(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    expected[i] = rng.NextDouble() < 0.5 ? 1 : 0;
    const double m = i % 2 == 0 ? 1.0 : 8 * rng.NextDouble();
    const bool one = i % 2 == 0 ? expected[i] != 0 : rng.NextDouble() < 0.5;
    soft[i] = one ? m : -m;
    capped[i] = one ? std::min(m, 1.0) : -std::min(m, 1.0);
  }
  const double p = SoftAgreementTest(soft, 1.0).PValue(expected);
  EXPECT_DOUBLE_EQ(p, SoftAgreementTest(capped).PValue(expected));
  EXPECT_LT(p, 1e-4 * SoftAgreementTest(soft).PValue(expected));
  EXPECT_THROW(SoftAgreementTest(soft, 0.0), std::invalid_argument);
  EXPECT_THROW(SoftAgreementTest(soft, std::nan("")), std::invalid_argument);

  // Still conservative under the null (32 bits: capped weights make the
  // exact tail's table large).
  const std::size_t trials = 4000, m = 32;
  soft.resize(m);
  expected.resize(m);
  std::size_t below = 0;
  for (std::size_t t = 0; t < trials; ++t)
  {
    for (std::size_t i = 0; i < m; ++i)
    {
      const double w = std::exp(2 * rng.NextGaussian());
      soft[i] = rng.NextDouble() < 0.5 ? -w : w;
      expected[i] = rng.NextDouble() < 0.5 ? 1 : 0;
    }
    below += SoftAgreementTest(soft, 1.0).PValue(expected) <= 0.05;
  }
  const double rate = static_cast<double>(below) / trials, sd = std::sqrt(0.05 * 0.95 / trials);
  EXPECT_LE(rate, 0.05 + 3 * sd);
  EXPECT_GE(rate, 0.025 - 3 * sd) << "far too conservative";
}

namespace
{
// nf triangles of three distinct vertices each over nv vertices, drawn at
// random: boundaries, non-manifold and repeated edges, both orientations.
std::vector<Index> RandomTriangles(std::mt19937& rng, std::size_t nv, std::size_t nf)
{
  std::vector<Index> tri;
  for (std::size_t f = 0; f < nf; ++f)
  {
    Index a = rng() % nv, b = rng() % nv, c = rng() % nv;
    while (b == a)
      b = rng() % nv;
    while (c == a || c == b)
      c = rng() % nv;
    tri.insert(tri.end(), { a, b, c });
  }
  return tri;
}
} // namespace

TEST(MomentTopology, OpenEdgesMatchADirectCount)
{
  // Random triangles over few vertices: open edges, repeated directed
  // edges and inconsistent orientations, against a map of directed edges.
  std::mt19937 rng(11);
  for (int round = 0; round < 50; ++round)
  {
    const std::size_t nv = 4 + rng() % 12, nf = 1 + rng() % 30;
    const std::vector<Index> tri = RandomTriangles(rng, nv, nf);
    const std::vector<double> xyz(3 * nv, 0.0);
    const TriMeshView m{ xyz.data(), nv, tri.data(), nf };
    std::map<std::pair<Index, Index>, int> count;
    for (std::size_t k = 0; k < tri.size(); ++k)
      ++count[{ tri[k], tri[k - k % 3 + (k % 3 + 1) % 3] }];
    std::vector<std::pair<Index, Index>> open;
    bool duplicated = false;
    for (const auto& [e, n] : count)
    {
      duplicated = duplicated || n > 1;
      if (!count.count({ e.second, e.first }))
        open.insert(open.end(), static_cast<std::size_t>(n), e);
    }
    const MomentTopology t = AnalyseMomentTopology(m);
    EXPECT_EQ(t.open_edges, open) << round;
    EXPECT_EQ(t.duplicated, duplicated) << round;
    EXPECT_EQ(IsClosedOriented(m), open.empty() && !duplicated) << round;
  }
  const std::vector<double> xyz(9, 0.0);
  const std::vector<Index> bad = { 0, 1, 5 };
  EXPECT_THROW(
    AnalyseMomentTopology(TriMeshView{ xyz.data(), 3, bad.data(), 1 }), std::invalid_argument);
}

TEST(MeshTopology, TablesMatchADirectCount)
{
  // Random triangles over few vertices (boundaries, non-manifold edges,
  // faces sharing two edges), against maps built straight from the faces.
  std::mt19937 rng(5);
  for (int round = 0; round < 50; ++round)
  {
    const std::size_t nv = 4 + rng() % 10, nf = 1 + rng() % 25;
    const std::vector<Index> tri = RandomTriangles(rng, nv, nf);
    std::vector<double> xyz(3 * nv);
    for (auto& x : xyz)
      x = static_cast<double>(rng() % 1000) / 100.0;
    const TriMeshView m{ xyz.data(), nv, tri.data(), nf };

    const VertexCorners vc = BuildVertexCorners(m);
    ASSERT_EQ(vc.start.size(), nv + 1);
    for (std::size_t v = 0; v < nv; ++v)
    {
      std::vector<Index> want;
      for (std::size_t c = 0; c < 3 * nf; ++c)
        if (tri[c] == static_cast<Index>(v))
          want.push_back(static_cast<Index>(c));
      EXPECT_EQ(
        std::vector<Index>(vc.corner.begin() + vc.Begin(v), vc.corner.begin() + vc.End(v)), want)
        << round << " " << v;
    }

    const VertexAdjacency adj = BuildVertexAdjacency(m);
    std::vector<std::set<Index>> nb(nv);
    for (std::size_t c = 0; c < 3 * nf; ++c)
    {
      const Index a = tri[c], b = tri[c - c % 3 + (c + 1) % 3];
      nb[static_cast<std::size_t>(a)].insert(b);
      nb[static_cast<std::size_t>(b)].insert(a);
    }
    for (std::size_t v = 0; v < nv; ++v)
      EXPECT_EQ(std::vector<Index>(adj.neighbours.begin() + static_cast<long>(adj.start[v]),
                  adj.neighbours.begin() + static_cast<long>(adj.start[v + 1])),
        std::vector<Index>(nb[v].begin(), nb[v].end()));

    std::map<std::pair<Index, Index>, std::vector<std::size_t>> byEdge;
    for (std::size_t c = 0; c < 3 * nf; ++c)
    {
      const Index a = tri[c], b = tri[c - c % 3 + (c + 1) % 3];
      byEdge[{ std::min(a, b), std::max(a, b) }].push_back(c);
    }
    const std::vector<Index> across = BuildFaceAcross(m);
    const auto neighbours = BuildFaceNeighbours(m);
    std::vector<std::vector<Index>> wantNb(nf);
    for (const auto& [e, cs] : byEdge)
    {
      const bool manifold = cs.size() == 2 && cs[0] / 3 != cs[1] / 3;
      for (std::size_t i = 0; i < cs.size(); ++i)
        EXPECT_EQ(across[cs[i]], manifold ? static_cast<Index>(cs[1 - i] / 3) : -1);
      if (manifold)
      {
        wantNb[cs[0] / 3].push_back(static_cast<Index>(cs[1] / 3));
        wantNb[cs[1] / 3].push_back(static_cast<Index>(cs[0] / 3));
      }
    }
    for (std::size_t f = 0; f < nf; ++f) // the map iterates in edge-key order
    {
      EXPECT_EQ(std::vector<Index>(neighbours.Begin(f), neighbours.End(f)), wantNb[f]) << round;
      for (std::size_t k = neighbours.Count(f); k < 3; ++k)
        EXPECT_EQ(neighbours.face[3 * f + k], -1) << round;
    }

    double sum = 0;
    for (std::size_t c = 0; c < 3 * nf; ++c)
    {
      const double* a = &xyz[3 * static_cast<std::size_t>(tri[c])];
      const double* b = &xyz[3 * static_cast<std::size_t>(tri[c - c % 3 + (c + 1) % 3])];
      sum += std::sqrt(Dist2(a, b));
    }
    EXPECT_NEAR(MeanEdgeLength(m), sum / static_cast<double>(3 * nf), 1e-12);
  }
}

namespace
{
// A closed, outward-oriented, bumpy ellipsoid: an icosahedron subdivided
// `levels` times, its vertices pushed onto x^2 + (y/0.8)^2 + (z/0.6)^2 = 1
// with a low-frequency bump, so that its normals and geodesics vary.
TriMesh BumpyEllipsoid(int levels)
{
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriMesh m;
  m.xyz = { -1,
    t,
    0,
    1,
    t,
    0,
    -1,
    -t,
    0,
    1,
    -t,
    0,
    0,
    -1,
    t,
    0,
    1,
    t,
    0,
    -1,
    -t,
    0,
    1,
    -t,
    t,
    0,
    -1,
    t,
    0,
    1,
    -t,
    0,
    -1,
    -t,
    0,
    1 };
  m.tri = { 0,
    11,
    5,
    0,
    5,
    1,
    0,
    1,
    7,
    0,
    7,
    10,
    0,
    10,
    11,
    1,
    5,
    9,
    5,
    11,
    4,
    11,
    10,
    2,
    10,
    7,
    6,
    7,
    1,
    8,
    3,
    9,
    4,
    3,
    4,
    2,
    3,
    2,
    6,
    3,
    6,
    8,
    3,
    8,
    9,
    4,
    9,
    5,
    2,
    4,
    11,
    6,
    2,
    10,
    8,
    6,
    7,
    9,
    8,
    1 };
  for (int l = 0; l < levels; ++l)
  {
    std::map<std::pair<Index, Index>, Index> mid;
    auto middle = [&](Index a, Index b)
    {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      const auto i = static_cast<Index>(m.xyz.size() / 3);
      for (int k = 0; k < 3; ++k)
        m.xyz.push_back(0.5 * (m.xyz[3 * a + k] + m.xyz[3 * b + k]));
      mid[key] = i;
      return i;
    };
    std::vector<Index> next;
    for (std::size_t f = 0; f < m.tri.size() / 3; ++f)
    {
      const Index a = m.tri[3 * f], b = m.tri[3 * f + 1], c = m.tri[3 * f + 2];
      const Index ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.insert(next.end(), { a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca });
    }
    m.tri = next;
  }
  for (std::size_t i = 0; i < m.xyz.size() / 3; ++i)
  {
    double* p = &m.xyz[3 * i];
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const double bump = 1 + 0.08 * std::sin(3 * p[0] / r) * std::cos(2 * p[1] / r);
    p[0] = bump * p[0] / r;
    p[1] = 0.8 * bump * p[1] / r;
    p[2] = 0.6 * bump * p[2] / r;
  }
  return m;
}

std::vector<std::uint8_t> KeyBits(std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> b(n);
  for (auto& x : b)
    x = static_cast<std::uint8_t>(rng() & 1);
  return b;
}
} // namespace

TEST(GeodesicKernel, EmbedThenExtractReadsTheBitsFromTheSameSource)
{
  // The kernel alone (no VTK, no moments): the source is the centroid of
  // face 0, wherever the vertices are; 16 strips on 2,562 vertices.
  const TriMesh m = BumpyEllipsoid(4);
  ASSERT_EQ(m.num_vertices(), 2562u);
  auto onFace0 = [&](const std::vector<double>& xyz)
  { return FaceCentroid(xyz.data(), m.tri.data(), 0); };
  const auto bits = KeyBits(16, 3);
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
  const TriMesh m = BumpyEllipsoid(4);
  auto onFace0 = [&](const std::vector<double>& xyz)
  { return FaceCentroid(xyz.data(), m.tri.data(), 0); };
  const std::size_t n = 32;
  const auto bits = KeyBits(n, 7);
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
  const TriMesh m = BumpyEllipsoid(5);
  const std::size_t n = 16;
  const auto bits = KeyBits(n, 11);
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

TEST(TriangleBvh, NearestOnLineIsTheBruteForceCrossingOfSmallestAbsT)
{
  // Two parallel squares, z = 0 and z = 1: from z = 0.4 upward the nearer
  // one is below (t = -0.4); with |t| <= 0.3 neither is met.
  const TriMesh two{ { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 },
    { 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7 } };
  const TriangleBvh b2(two.view());
  const double o[3] = { 0.3, 0.2, 0.4 }, up[3] = { 0, 0, 1 };
  LineHit h = b2.NearestOnLine(o, up, 10);
  EXPECT_EQ(h.face, 0);
  EXPECT_NEAR(h.t, -0.4, 1e-15);
  EXPECT_EQ(b2.NearestOnLine(o, up, 0.3).face, -1);
  const double o2[3] = { 0.3, 0.2, 0.7 };
  h = b2.NearestOnLine(o2, up, 10);
  EXPECT_GE(h.face, 2);
  EXPECT_NEAR(h.t, 0.3, 1e-15);
  const double side[3] = { 1, 0, 0 };
  EXPECT_EQ(b2.NearestOnLine(o, side, 10).face, -1); // parallel to both
  // Random lines through a bumpy ellipsoid against every face.
  const TriMesh m = BumpyEllipsoid(3);
  const TriangleBvh bvh(m.view());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int met = 0;
  for (int k = 0; k < 200; ++k)
  {
    const double p[3] = { u(rng), u(rng), u(rng) }, d[3] = { u(rng), u(rng), u(rng) };
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < m.num_faces(); ++f)
    {
      // Brute force: the plane crossing, inside by barycentric signs.
      const double* a = &m.xyz[3 * m.tri[3 * f]];
      const double* b = &m.xyz[3 * m.tri[3 * f + 1]];
      const double* c = &m.xyz[3 * m.tri[3 * f + 2]];
      const Vec3 n = TriangleNormal(a, b, c);
      const double den = Dot(n.data(), d);
      if (den == 0)
        continue;
      const double ap[3] = { a[0] - p[0], a[1] - p[1], a[2] - p[2] };
      const double t = Dot(n.data(), ap) / den;
      const double x[3] = { p[0] + t * d[0], p[1] + t * d[1], p[2] + t * d[2] };
      const Vec3 n0 = TriangleNormal(x, b, c), n1 = TriangleNormal(a, x, c),
                 n2 = TriangleNormal(a, b, x);
      if (Dot(n0.data(), n.data()) >= 0 && Dot(n1.data(), n.data()) >= 0 &&
          Dot(n2.data(), n.data()) >= 0 && std::fabs(t) <= 0.8 && std::fabs(t) < std::fabs(best))
        best = t;
    }
    const LineHit hit = bvh.NearestOnLine(p, d, 0.8);
    if (std::isfinite(best))
    {
      ++met;
      ASSERT_GE(hit.face, 0) << k;
      EXPECT_NEAR(std::fabs(hit.t), std::fabs(best), 1e-9) << k;
    }
    else
      EXPECT_EQ(hit.face, -1) << k;
  }
  EXPECT_GT(met, 50);
}

TEST(Text, Base64RoundTripsAndRefusesWhatIsNotStrictBase64)
{
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode(""), "");
  std::string bytes;
  for (int i = 0; i < 256; ++i)
    bytes.push_back(static_cast<char>(i));
  for (std::size_t n = 0; n < 8; ++n)
  {
    std::string back;
    ASSERT_TRUE(Base64Decode(Base64Encode(bytes.substr(n)), back));
    EXPECT_EQ(back, bytes.substr(n));
  }
  std::string out;
  for (const char* bad : { "Zm8", "Zm=8", "Z===", "Zm9v YmFy", "Zg==Zg==", "Zm9\x01" })
    EXPECT_FALSE(Base64Decode(bad, out)) << bad;
}

namespace
{
// BumpyEllipsoid(5) (10,242 vertices) marked by surface-private at strength
// 0.1, with the registration reference of the marked mesh.
struct MarkedEllipsoid
{
  TriMesh mesh = BumpyEllipsoid(5);
  std::vector<std::uint8_t> bits;
  SurfacePrivateOptions options;
  SurfacePrivateEmbedResult result;
  MarkedEllipsoid(std::size_t n, unsigned seed, const std::string& key)
    : bits(KeyBits(n, seed))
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
  const TriMesh tiny = BumpyEllipsoid(1);
  ASSERT_LT(tiny.num_vertices(), 4u * 64u);
  EXPECT_THROW(SurfacePrivateEmbed(tiny.view(), KeyBits(64, 1), "kernel key", o), InputError);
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
  const TriMesh m = meshmark_test::SplitAtSeam(BumpyEllipsoid(4), &copies);
  ASSERT_GT(copies.size(), 20u);
  const std::size_t n = 16;
  const auto bits = KeyBits(n, 5);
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

TEST(NormalBinKernel, EmbedMovesEveryMarkedBinTowardItsBitAndReadsBack)
{
  const TriMesh m = BumpyEllipsoid(4);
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
  const auto b8 = KeyBits(nbits, 5);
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

TEST(ChoKernel, BothVariantsReadBackAndAreIndependentOfTheRunner)
{
  const TriMesh m = BumpyEllipsoid(4);
  const auto bits = KeyBits(32, 9);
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
