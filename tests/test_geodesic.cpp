// SPDX-License-Identifier: GPL-3.0-or-later
// Luo & Bors geodesic watermark: volume moments, fast marching against
// CGAL's exact geodesics and heat method, strips, embedding and extraction.
#include "attacks/attack_similarity.h"
#include "calibration.h"
#include "cgal/cgal_geodesics.h"
#include "cli_support.h"
#include "crypto/detection.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "geodesic_watermark.h"
#include "geometry/fast_marching.h"
#include "geometry/triangle_bvh.h"
#include "geometry/volume_moments.h"
#include "pipeline.h"
#include "trace.h"
#include "trial_support.h"

#include "MeshMarkPolyDataAccess.h"
#include "test_attack_helper.h"
#include "test_support.h"

#include "vtkChoEmbed.h"
#include "vtkChoExtract.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkGeodesicEmbed.h"
#include "vtkGeodesicExtract.h"
#include "vtkGeodesicSource.h"
#include "vtkLoopSubdivisionFilter.h"
#include "vtkMassProperties.h"
#include "vtkNew.h"
#include "vtkSurfaceDistance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <queue>
#include <tuple>

using namespace meshmark;

namespace
{
TriMesh Load(const std::string& name)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(name));
  TriMesh m;
  EXPECT_EQ(TrianglesFromPolyData(pd, m), "");
  return m;
}

double MeanEdge(const TriMesh& m)
{
  double s = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
    {
      const double* a = &m.xyz[3 * m.tri[3 * f + k]];
      const double* b = &m.xyz[3 * m.tri[3 * f + (k + 1) % 3]];
      s += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
    }
  return s / static_cast<double>(3 * m.num_faces());
}

// Plain Dijkstra over the edges.
std::vector<double> EdgeDijkstra(const TriMesh& m, Index src)
{
  const std::size_t n = m.num_vertices();
  std::vector<std::vector<std::pair<Index, double>>> adj(n);
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
    {
      const Index a = m.tri[3 * f + k], b = m.tri[3 * f + (k + 1) % 3];
      const double* p = &m.xyz[3 * a];
      const double* q = &m.xyz[3 * b];
      const double l = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                 (p[2] - q[2]) * (p[2] - q[2]));
      adj[static_cast<std::size_t>(a)].push_back({ b, l });
      adj[static_cast<std::size_t>(b)].push_back({ a, l });
    }
  std::vector<double> d(n, 1e300);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> h;
  d[static_cast<std::size_t>(src)] = 0;
  h.push({ 0, src });
  while (!h.empty())
  {
    const auto [dv, v] = h.top();
    h.pop();
    if (dv != d[static_cast<std::size_t>(v)])
      continue;
    for (const auto& [w, l] : adj[static_cast<std::size_t>(v)])
      if (dv + l < d[static_cast<std::size_t>(w)])
      {
        d[static_cast<std::size_t>(w)] = dv + l;
        h.push({ dv + l, w });
      }
  }
  return d;
}

struct ErrorStats
{
  double mean = 0, p99 = 0;
};
ErrorStats RelativeError(const std::vector<double>& d,
  const std::vector<double>& exact,
  double minDist)
{
  std::vector<double> e;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (exact[i] > minDist)
      e.push_back(std::fabs(d[i] - exact[i]) / exact[i]);
  ErrorStats s;
  if (e.empty())
    return s;
  s.mean = std::accumulate(e.begin(), e.end(), 0.0) / static_cast<double>(e.size());
  std::sort(e.begin(), e.end());
  s.p99 = e[static_cast<std::size_t>(0.99 * static_cast<double>(e.size() - 1))];
  return s;
}

SurfacePoint AtVertex(const TriMesh& m, Index v)
{
  SurfacePoint s;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.tri[3 * f + k] == v)
      {
        s.face = static_cast<Index>(f);
        for (int j = 0; j < 3; ++j)
          s.point[static_cast<std::size_t>(j)] = m.xyz[3 * v + j];
        return s;
      }
  return s;
}
} // namespace

TEST(FastMarching, PlanarGridGivesEuclideanDistances)
{
  // A jittered planar grid: every update is planar, so the error is the
  // scheme's alone.
  TriMesh m;
  const int n = 60;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
    {
      const double jit = 0.2 * std::sin(12.9898 * i + 78.233 * j);
      m.xyz.insert(m.xyz.end(), { i + jit, j - jit * 0.5, 0.0 });
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
    {
      const Index a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.tri.insert(m.tri.end(), { a, b, d, a, d, c });
    }
  SurfacePoint src;
  src.face = 2 * (30 * n + 30);
  const Index* t = &m.tri[static_cast<std::size_t>(3 * src.face)];
  for (int k = 0; k < 3; ++k)
    src.point[static_cast<std::size_t>(k)] =
      (m.xyz[3 * t[0] + k] + m.xyz[3 * t[1] + k] + m.xyz[3 * t[2] + k]) / 3;
  FastMarching fm(m.view());
  const auto d = fm.Distances(src);
  std::vector<double> exact(d.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    exact[i] = std::hypot(m.xyz[3 * i] - src.point[0], m.xyz[3 * i + 1] - src.point[1]);
  const ErrorStats e = RelativeError(d, exact, 5.0);
  std::printf("planar grid: mean relative error %.4f %%, p99 %.4f %%, %zu obtuse angles split\n",
    100 * e.mean,
    100 * e.p99,
    fm.NumSplits());
  EXPECT_LT(e.mean, 0.01);
  for (std::size_t i = 0; i < d.size(); ++i)
    ASSERT_GE(d[i], exact[i] * (1 - 1e-9)); // never shorter than straight
}

class FastMarchingAccuracy : public ::testing::TestWithParam<const char*>
{
};

TEST_P(FastMarchingAccuracy, BeatsTheHeatMethodAgainstExactGeodesics)
{
  const TriMesh m = Load(GetParam());
  const Index src = static_cast<Index>(m.num_vertices() / 3);
  const SurfacePoint s = AtVertex(m, src);
  const auto exact = CgalExactGeodesicDistances(m.view(), s);
  FastMarching fm(m.view());
  const auto ours = fm.Distances(s);
  const auto heat = CgalHeatGeodesicDistances(m.view(), src, false);
  const auto heatId = CgalHeatGeodesicDistances(m.view(), src, true);
  const auto dij = EdgeDijkstra(m, src);
  const double minDist = 5 * MeanEdge(m);
  const ErrorStats eo = RelativeError(ours, exact, minDist),
                   eh = RelativeError(heat, exact, minDist),
                   ei = RelativeError(heatId, exact, minDist),
                   ed = RelativeError(dij, exact, minDist);
  std::printf("%s (%zu vertices, %zu obtuse angles split, %zu unsplit): relative error vs exact, "
              "mean / p99: fast marching %.3f / %.3f %%, heat (direct) %.3f / %.3f %%, heat "
              "(intrinsic Delaunay) %.3f / %.3f %%, edge Dijkstra %.3f / %.3f %%\n",
    GetParam(),
    m.num_vertices(),
    fm.NumSplits(),
    fm.NumUnsplit(),
    100 * eo.mean,
    100 * eo.p99,
    100 * eh.mean,
    100 * eh.p99,
    100 * ei.mean,
    100 * ei.p99,
    100 * ed.mean,
    100 * ed.p99);
  EXPECT_LT(eo.mean, eh.mean);
  EXPECT_LT(eo.mean, ed.mean);
}

INSTANTIATE_TEST_SUITE_P(RealMeshes,
  FastMarchingAccuracy,
  ::testing::Values("armadillo.off", "bunny00.off"),
  [](const auto& info)
  {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

namespace
{
// Angle (degrees) of the rotation taking frame a's axes to frame b's, after
// undoing the known rotation Q applied to the mesh of b.
double FrameAngleDegrees(const MomentFrame& a, const MomentFrame& b, const std::array<double, 9>& Q)
{
  // Expected: b.axes = a.axes Q^T, so E = b.axes Q a.axes^T = I.
  double M[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      double s = 0;
      for (int k = 0; k < 3; ++k)
      {
        double bq = 0;
        for (int l = 0; l < 3; ++l)
          bq += b.axes[static_cast<std::size_t>(i)][static_cast<std::size_t>(l)] *
                Q[static_cast<std::size_t>(3 * l + k)];
        s += bq * a.axes[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
      }
      M[i][j] = s;
    }
  const double c = std::clamp((M[0][0] + M[1][1] + M[2][2] - 1) / 2, -1.0, 1.0);
  return std::acos(c) * 180 / M_PI;
}

// "name:level" as the command line spells it.
using meshmark_test::Attack;
} // namespace

class MomentAlignment : public ::testing::TestWithParam<const char*>
{
};

TEST_P(MomentAlignment, RecoversThePoseOfTransformedAndAttackedCopies)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(GetParam()));
  TriMesh m;
  ASSERT_EQ(TrianglesFromPolyData(pd, m), "");
  const MomentFrame ref = ComputeMomentFrame(m.view());
  ASSERT_TRUE(ref.closed) << GetParam();
  std::printf("%s: skewness %.3f %.3f %.3f, eigenvalue ratios %.3f %.3f\n",
    GetParam(),
    ref.skewness[0],
    ref.skewness[1],
    ref.skewness[2],
    ref.eigenvalues[1] / ref.eigenvalues[0],
    ref.eigenvalues[2] / ref.eigenvalues[1]);
  for (const char* attack : { "none", "noise:0.1", "simplify:50" })
  {
    auto attacked = std::string(attack) == "none" ? pd : Attack(pd, attack);
    TriMesh a;
    ASSERT_EQ(TrianglesFromPolyData(attacked, a), "");
    for (std::uint64_t seed : { 1, 2, 3 })
    {
      const Similarity sim = DrawSimilarity(seed, 1.0);
      TriMesh t = a;
      ApplySimilarity(t.xyz.data(), t.num_vertices(), sim);
      const MomentFrame f = ComputeMomentFrame(t.view());
      const double angle = FrameAngleDegrees(ref, f, sim.rotation);
      std::printf("  %s, similarity %llu: axes within %.4f degrees\n",
        attack,
        static_cast<unsigned long long>(seed),
        angle);
      EXPECT_LT(angle, 0.5) << GetParam() << " " << attack << " seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(ClosedRealMeshes,
  MomentAlignment,
  ::testing::Values("armadillo.off", "bunny00.off", "camel.off", "cow.off"),
  [](const auto& info)
  {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

namespace
{
std::array<double, 3> SourceOf(vtkPolyData* pd, const std::string& key, vtkIdType* face = nullptr)
{
  vtkNew<vtkGeodesicSource> s;
  s->SetKeyText(key.c_str());
  s->SetInputData(pd);
  s->Update();
  std::array<double, 3> p{};
  vtkPolyData* out = s->GetOutput();
  EXPECT_EQ(out->GetNumberOfPoints(), 1);
  if (out->GetNumberOfPoints() == 1)
    out->GetPoint(0, p.data());
  if (face)
    *face = static_cast<vtkIdType>(
      out->GetFieldData()->GetArray("GeodesicSourceFace")->GetComponent(0, 0));
  return p;
}
} // namespace

class GeodesicSourceStability : public ::testing::TestWithParam<const char*>
{
};

TEST_P(GeodesicSourceStability, SourceMovesLittleUnderAttacks)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(GetParam()));
  const double diag = pd->GetLength();
  for (const char* key : { "key one", "key two", "key three" })
  {
    const auto p0 = SourceOf(pd, key);
    for (const char* attack :
      { "noise:0.1", "simplify:50", "simplify:70", "subdivide:loop", "smooth:10" })
    {
      const auto p1 = SourceOf(Attack(pd, attack), key);
      const double d = std::hypot(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]) / diag * 100;
      std::printf(
        "%s key '%s' %s: source moved %.4f %% of the diagonal\n", GetParam(), key, attack, d);
      EXPECT_LT(d, 1.0) << GetParam() << " " << key << " " << attack;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RealMeshes,
  GeodesicSourceStability,
  ::testing::Values("armadillo.off", "bunny00.off"),
  [](const auto& info)
  {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

namespace
{
struct Marked
{
  vtkSmartPointer<vtkPolyData> mesh;
  int unreached = 0;
};

Marked GeodesicEmbedMesh(vtkPolyData* in,
  int variant,
  const std::string& key,
  const std::string& hex,
  double strength = 0)
{
  vtkNew<vtkGeodesicEmbed> e;
  e->SetVariant(variant);
  e->SetKeyText(key.c_str());
  e->SetPayloadHex(hex.c_str());
  e->SetNumberOfBits(64);
  if (strength > 0)
    e->SetStrength(strength);
  e->SetInputData(in);
  e->Update();
  Marked m;
  m.mesh = vtkSmartPointer<vtkPolyData>::New();
  m.mesh->DeepCopy(e->GetOutput());
  m.unreached = e->GetUnreachedBits();
  return m;
}

std::string GeodesicExtractBits(vtkPolyData* in, int variant, const std::string& key)
{
  vtkNew<vtkGeodesicExtract> x;
  x->SetVariant(variant);
  x->SetKeyText(key.c_str());
  x->SetNumberOfBits(64);
  x->SetInputData(in);
  x->Update();
  return x->GetBitsString();
}
} // namespace

class GeodesicRoundTrip : public ::testing::TestWithParam<std::tuple<const char*, int>>
{
};

TEST_P(GeodesicRoundTrip, CleanTransformedAndReorderedCopiesReadBack)
{
  const auto [name, variant] = GetParam();
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(name));
  const std::string hex =
    meshmark_test::RandomPayload(std::hash<std::string>()(name) + variant, 64);
  const std::string bits = meshmark_test::HexToBitString(hex, 64);
  const Marked m = GeodesicEmbedMesh(pd, variant, "round trip key", hex);
  EXPECT_EQ(m.mesh->GetNumberOfPoints(), pd->GetNumberOfPoints());
  const double clean =
    meshmark_test::Ber(GeodesicExtractBits(m.mesh, variant, "round trip key"), bits);
  const double moved = meshmark_test::Ber(
    GeodesicExtractBits(Attack(m.mesh, "similarity", 11), variant, "round trip key"), bits);
  const double reordered = meshmark_test::Ber(
    GeodesicExtractBits(Attack(m.mesh, "reorder", 12), variant, "round trip key"), bits);
  std::printf("%s %s: BER clean %.4f, after a similarity %.4f, after reordering %.4f; vertex RMS "
              "displacement %.4f %% of the diagonal\n",
    name,
    variant ? "geodesic-var" : "geodesic-mean",
    clean,
    moved,
    reordered,
    meshmark_test::RmsVertexDisplacementPercent(pd, m.mesh));
  EXPECT_EQ(clean, 0.0);
  EXPECT_EQ(moved, 0.0);
  EXPECT_EQ(reordered, 0.0);
}

TEST(GeodesicSource, SurfaceOfRevolutionPutsTheSourceOnItsAxis)
{
  // mushroom.off is a surface of revolution: e1 and e2 have the same
  // moment, its frame may turn freely about e3, and a key direction in it
  // moved with the embedding's own moves (59 of 64 strips unreached at
  // strength 0.29 before this rule). The source now lies on e3, whatever
  // the key; other meshes keep their key directions.
  auto mush = meshmark_test::LoadMesh(meshmark_test::DataPath("mushroom.off"));
  auto cow = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  TriMesh m, c;
  ASSERT_EQ(TrianglesFromPolyData(mush, m), "");
  ASSERT_EQ(TrianglesFromPolyData(cow, c), "");
  EXPECT_EQ(SymmetryAxis(ComputeMomentFrame(m.view())), 2);
  EXPECT_EQ(SymmetryAxis(ComputeMomentFrame(c.view())), -1);
  const double diag = mush->GetLength();
  const auto p0 = SourceOf(mush, "key one");
  const auto q0 = SourceOf(cow, "key one"), q1 = SourceOf(cow, "key two");
  EXPECT_GT(std::hypot(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]), 0.01 * cow->GetLength());
  for (const char* key : { "key two", "key three" })
  {
    const auto p = SourceOf(mush, key);
    EXPECT_LT(std::hypot(p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]), 1e-9 * diag) << key;
  }
  for (const char* attack : { "noise:0.1", "simplify:50" })
  {
    const auto p = SourceOf(Attack(mush, attack), "key one");
    EXPECT_LT(std::hypot(p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]), 0.01 * diag) << attack;
  }
  // And the mark reads back from a copy in another pose and order.
  for (int variant : { 0, 1 })
  {
    const std::string hex = meshmark_test::RandomPayload(77 + variant, 64);
    const Marked mk = GeodesicEmbedMesh(mush, variant, "revolution key", hex);
    const double ber = meshmark_test::Ber(
      GeodesicExtractBits(
        Attack(Attack(mk.mesh, "similarity", 5), "reorder", 6), variant, "revolution key"),
      meshmark_test::HexToBitString(hex, 64));
    std::printf("mushroom.off %s: %d strips unreached, BER after similarity + reorder %.4f\n",
      variant ? "geodesic-var" : "geodesic-mean",
      mk.unreached,
      ber);
    EXPECT_LE(ber * 64, mk.unreached + 1e-9);
    EXPECT_LE(mk.unreached, 4);
  }
}

TEST(GeodesicWatermark, SignHypothesisDoesNotDependOnTheStrengthGiven)
{
  // man.off: e2's skewness is 0.009, so extraction tries both signs. With
  // this key, ProMean embedded at 0.036 and read at the default strength
  // (0.1) picked the wrong sign by the clipped mean of |soft| (BER 0.44).
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("man.off"));
  const std::string hex = "0123456789abcdef";
  const Marked mk = GeodesicEmbedMesh(pd, 0, "hyp key 4", hex, 0.036);
  std::string first;
  for (double a : { 0.036, 0.1, 0.4 })
  {
    vtkNew<vtkGeodesicExtract> x;
    x->SetVariant(0);
    x->SetKeyText("hyp key 4");
    x->SetNumberOfBits(64);
    x->SetStrength(a);
    x->SetInputData(mk.mesh);
    x->Update();
    EXPECT_EQ(x->GetSignHypotheses(), 2);
    const double ber =
      meshmark_test::Ber(x->GetBitsString(), meshmark_test::HexToBitString(hex, 64));
    std::printf("man.off geodesic-mean at 0.036, read at %.3f: BER %.4f (%d strips unreached)\n",
      a,
      ber,
      mk.unreached);
    EXPECT_LE(ber * 64, mk.unreached + 1e-9) << a;
    if (first.empty())
      first = x->GetBitsString();
    EXPECT_EQ(x->GetBitsString(), first) << a;
  }
}

TEST(GeodesicWatermark, RefusesWhenTheFrontReachesTooFewVertices)
{
  // teapot.js: 32 unwelded patches of 792 vertices in all; the front from
  // a source reaches only its own patch. Embedding 64 strips there left 55
  // unreached before this check; now it is an input error that says why.
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("teapot.js"));
  TriMesh m;
  ASSERT_EQ(TrianglesFromPolyData(pd, m), "");
  ASSERT_GE(m.num_vertices(), 4u * 64u); // the plain vertex count would pass
  auto onFirstFace = [&](const std::vector<double>& xyz)
  { return FaceCentroid(xyz.data(), m.tri.data(), 0); };
  GeodesicOptions o;
  const std::vector<std::uint8_t> bits(64, 1);
  try
  {
    GeodesicEmbed(m.view(), bits, GeodesicStripAssignment("k", 64), o, onFirstFace);
    ADD_FAILURE() << "no error for a mesh whose reached part is too small";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("other connected components"), std::string::npos)
      << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(ClosedRealMeshes,
  GeodesicRoundTrip,
  ::testing::Combine(::testing::Values("bunny00.off", "camel.off", "cow.off", "elephant.off"),
    ::testing::Values(0, 1)),
  [](const auto& info)
  {
    std::string n = std::get<0>(info.param);
    return n.substr(0, n.find('.')) + (std::get<1>(info.param) ? "_var" : "_mean");
  });

TEST(GeodesicWatermark, WrongKeysReadNoise)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("bunny00.off"));
  const std::string hex = meshmark_test::RandomPayload(99, 64);
  const std::string bits = meshmark_test::HexToBitString(hex, 64);
  for (int variant : { 0, 1 })
  {
    const Marked m = GeodesicEmbedMesh(pd, variant, "the owner's key", hex);
    double sum = 0;
    for (int k = 0; k < 20; ++k)
      sum += meshmark_test::Ber(
        GeodesicExtractBits(m.mesh, variant, "wrong key " + std::to_string(k)), bits);
    const double mean = sum / 20;
    std::printf("bunny00 %s: mean BER over 20 wrong keys %.4f\n",
      variant ? "geodesic-var" : "geodesic-mean",
      mean);
    EXPECT_GE(mean, 0.4);
    EXPECT_LE(mean, 0.6);
  }
}

TEST(FastMarching, ErrorFallsUnderLoopRefinement)
{
  // First-order convergence: the same surface point as source on cow.off
  // refined by Loop subdivision, each level against its own exact
  // geodesics.
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  TriMesh base;
  ASSERT_EQ(TrianglesFromPolyData(pd, base), "");
  const double src[3] = { base.xyz[0], base.xyz[1], base.xyz[2] };
  double previous = 1e9;
  vtkSmartPointer<vtkPolyData> level = pd;
  for (int l = 0; l < 3; ++l)
  {
    if (l > 0)
    {
      vtkNew<vtkLoopSubdivisionFilter> loop;
      loop->SetNumberOfSubdivisions(1);
      loop->SetInputData(level);
      loop->Update();
      level = vtkSmartPointer<vtkPolyData>::New();
      level->DeepCopy(loop->GetOutput());
    }
    TriMesh m;
    ASSERT_EQ(TrianglesFromPolyData(level, m), "");
    const TriangleBvh bvh(m.view());
    const ClosestHit h = bvh.Closest(src);
    SurfacePoint s;
    s.face = h.face;
    s.point = h.point;
    const auto exact = CgalExactGeodesicDistances(m.view(), s);
    FastMarching fm(m.view());
    const ErrorStats e = RelativeError(fm.Distances(s), exact, 5 * MeanEdge(m));
    FastMarching direct(m.view(), false);
    const ErrorStats ed = RelativeError(direct.Distances(s), exact, 5 * MeanEdge(m));
    std::printf("cow.off Loop level %d (%zu vertices): fast marching mean relative error %.3f %% "
                "(p99 %.3f %%); without unfolding %.3f %% (p99 %.3f %%)\n",
      l,
      m.num_vertices(),
      100 * e.mean,
      100 * e.p99,
      100 * ed.mean,
      100 * ed.p99);
    EXPECT_LT(e.mean, previous) << "level " << l;
    previous = e.mean;
  }
}

namespace
{
// The mark of one method at one strength: embed, then BER after noise.
struct MethodRun
{
  std::string method;
  double strength = 0, ber = 0, mrms = 0, normal_degrees = 0;
};

vtkSmartPointer<vtkPolyData> EmbedWith(vtkPolyData* in,
  const std::string& method,
  double a,
  const std::string& hex)
{
  vtkSmartPointer<vtkMeshMarkEmbedFilter> e;
  if (method.rfind("cho", 0) == 0)
  {
    auto c = vtkSmartPointer<vtkChoEmbed>::New();
    c->SetVariant(method == "cho-mean" ? 0 : 1);
    e = c;
  }
  else
  {
    auto g = vtkSmartPointer<vtkGeodesicEmbed>::New();
    g->SetVariant(method == "geodesic-mean" ? 0 : 1);
    e = g;
  }
  e->SetKeyText("surface key");
  e->SetPayloadHex(hex.c_str());
  e->SetStrength(a);
  e->SetInputData(in);
  e->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(vtkPolyData::SafeDownCast(e->GetOutputDataObject(0)));
  return out;
}

std::string ExtractWith(vtkPolyData* in, const std::string& method, double a)
{
  vtkSmartPointer<vtkMeshMarkExtractFilter> x;
  if (method.rfind("cho", 0) == 0)
  {
    auto c = vtkSmartPointer<vtkChoExtract>::New();
    c->SetVariant(method == "cho-mean" ? 0 : 1);
    x = c;
  }
  else
  {
    auto g = vtkSmartPointer<vtkGeodesicExtract>::New();
    g->SetVariant(method == "geodesic-mean" ? 0 : 1);
    x = g;
  }
  x->SetKeyText("surface key");
  x->SetStrength(a);
  x->SetInputData(in);
  x->Update();
  return x->GetBitsString();
}

double MeanNormalChangeDegrees(const TriMesh& a, const TriMesh& b)
{
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t f = 0; f < a.num_faces(); ++f)
  {
    double na[3], nb[3];
    for (const TriMesh* m : { &a, &b })
    {
      const double* p = &m->xyz[3 * m->tri[3 * f]];
      const double* q = &m->xyz[3 * m->tri[3 * f + 1]];
      const double* r = &m->xyz[3 * m->tri[3 * f + 2]];
      const double u[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
      const double w[3] = { r[0] - p[0], r[1] - p[1], r[2] - p[2] };
      double* out = m == &a ? na : nb;
      out[0] = u[1] * w[2] - u[2] * w[1];
      out[1] = u[2] * w[0] - u[0] * w[2];
      out[2] = u[0] * w[1] - u[1] * w[0];
    }
    const double la = std::sqrt(na[0] * na[0] + na[1] * na[1] + na[2] * na[2]);
    const double lb = std::sqrt(nb[0] * nb[0] + nb[1] * nb[1] + nb[2] * nb[2]);
    if (!(la > 0 && lb > 0))
      continue;
    const double c =
      std::clamp((na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2]) / (la * lb), -1.0, 1.0);
    sum += std::acos(c) * 180 / M_PI;
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0;
}

MethodRun Measure(vtkPolyData* mesh, const std::string& method, double a, const std::string& hex)
{
  MethodRun r;
  r.method = method;
  r.strength = a;
  auto marked = EmbedWith(mesh, method, a, hex);
  const std::string bits = meshmark_test::HexToBitString(hex, 64);
  for (std::uint64_t seed : { 21, 22, 23 })
    r.ber +=
      meshmark_test::Ber(ExtractWith(Attack(marked, "noise:0.1", seed), method, a), bits) / 3;
  vtkNew<vtkSurfaceDistance> d;
  d->SetReferenceData(mesh);
  d->SetDistortedData(marked);
  d->Update();
  r.mrms = d->GetMRMS();
  TriMesh ta, tb;
  TrianglesFromPolyData(mesh, ta);
  TrianglesFromPolyData(marked, tb);
  r.normal_degrees = MeanNormalChangeDegrees(ta, tb);
  return r;
}

// The weakest strength whose BER after noise of 0.1 % is at most 0.05
// (bisection on a log scale).
MethodRun AtBer(vtkPolyData* mesh, const std::string& method, const std::string& hex)
{
  double lo = 0.002, hi = 0.45;
  MethodRun best = Measure(mesh, method, hi, hex);
  for (int it = 0; it < 7; ++it)
  {
    const double mid = std::sqrt(lo * hi);
    const MethodRun r = Measure(mesh, method, mid, hex);
    if (r.ber <= 0.05)
    {
      hi = mid;
      best = r;
    }
    else
      lo = mid;
  }
  return best;
}
} // namespace

TEST(GeodesicWatermark, PreservesTheSurfaceBetterThanChoAtEqualRobustness)
{
  // The paper's central claim: at equal robustness to noise, moving
  // vertices within the surface distorts it less than moving them radially.
  for (const char* name : { "bunny00.off", "armadillo.off" })
  {
    auto mesh = meshmark_test::LoadMesh(meshmark_test::DataPath(name));
    const std::string hex = meshmark_test::RandomPayload(4242, 64);
    std::map<std::string, MethodRun> r;
    for (const char* m : { "cho-mean", "geodesic-mean", "cho-var", "geodesic-var" })
    {
      r[m] = AtBer(mesh, m, hex);
      std::printf("%s %s: strength %.4f gives BER %.4f after noise 0.1 %%; embedding MRMS %.5f %%, "
                  "mean face-normal change %.4f degrees\n",
        name,
        m,
        r[m].strength,
        r[m].ber,
        r[m].mrms,
        r[m].normal_degrees);
    }
    // The claim holds on both. (Before the placement took the mark as an
    // offset from the front's distance it failed on armadillo: the moves
    // went to the marching's drift and turned the triangles more than
    // Cho's radial scaling.)
    EXPECT_LT(r["geodesic-mean"].mrms, r["cho-mean"].mrms) << name;
    EXPECT_LT(r["geodesic-var"].mrms, r["cho-var"].mrms) << name;
    EXPECT_LT(r["geodesic-mean"].normal_degrees, r["cho-mean"].normal_degrees) << name;
    EXPECT_LT(r["geodesic-var"].normal_degrees, r["cho-var"].normal_degrees) << name;
  }
}

TEST(MomentAlignment, ZerothMomentIsTheVolumeVtkMassPropertiesReports)
{
  for (const char* name : { "armadillo.off", "bunny00.off", "camel.off", "cow.off" })
  {
    auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(name));
    TriMesh m;
    ASSERT_EQ(TrianglesFromPolyData(pd, m), "");
    vtkNew<vtkMassProperties> mp;
    mp->SetInputData(pd);
    mp->Update();
    const MomentFrame f = ComputeMomentFrame(m.view());
    std::printf(
      "%s: volume %.9g (moments) vs %.9g (vtkMassProperties)\n", name, f.mass, mp->GetVolume());
    EXPECT_NEAR(f.mass, mp->GetVolume(), 1e-6 * mp->GetVolume()) << name;
    EXPECT_EQ(f.closing_faces, 0u) << name;
  }
}

TEST(MomentAlignment, OpenMeshHolesAreClosedForTheMoments)
{
  // Removing a few triangles from a closed mesh leaves the frame almost
  // unchanged: the cones over the holes stand in for the missing faces.
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("bunny00.off"));
  TriMesh m;
  ASSERT_EQ(TrianglesFromPolyData(pd, m), "");
  const MomentFrame full = ComputeMomentFrame(m.view());
  TriMesh holed = m;
  holed.tri.erase(holed.tri.begin() + 3 * 1000, holed.tri.begin() + 3 * 1003);
  const MomentFrame f = ComputeMomentFrame(holed.view());
  EXPECT_FALSE(f.closed);
  EXPECT_GT(f.closing_faces, 0u);
  const double angle = FrameAngleDegrees(full, f, { 1, 0, 0, 0, 1, 0, 0, 0, 1 });
  std::printf("bunny00 with 3 faces removed: %zu closing triangles, axes within %.5f degrees, "
              "volume %.6g vs %.6g\n",
    f.closing_faces,
    angle,
    f.mass,
    full.mass);
  EXPECT_LT(angle, 0.05);
  EXPECT_NEAR(f.mass, full.mass, 1e-3 * full.mass);
}

TEST(Calibration, StrengthStepsDownWhileThatLeavesFewerBitsUnreached)
{
  // Unreached bits fall with the strength down to 0.15, then rise again.
  auto unreached = [](double a)
  { return static_cast<int>(std::lround(std::fabs(a - 0.15) * 100)); };
  const auto r = ReduceWhileUnreached(unreached, 0.45);
  EXPECT_NEAR(r.first, 0.45 * 0.75 * 0.75 * 0.75 * 0.75, 1e-12); // 0.142, then 0.107 is worse
  EXPECT_EQ(r.second, unreached(r.first));
  // A step that does not help does not end the search: the next may leave
  // none (man.off, ProMean: 6 unreached at 0.15, 3 at 0.11, 0 at 0.08).
  const std::map<int, int> noisy{ { 45, 3 }, { 34, 3 }, { 25, 0 }, { 19, 0 } };
  const auto past = ReduceWhileUnreached(
    [&](double a) { return noisy.at(static_cast<int>(std::lround(a * 100))); }, 0.45);
  EXPECT_NEAR(past.first, 0.45 * 0.75 * 0.75, 1e-12);
  EXPECT_EQ(past.second, 0);
  // Nothing unreached: the calibrated strength stays.
  const auto same = ReduceWhileUnreached([](double) { return 0; }, 0.3);
  EXPECT_EQ(same.first, 0.3);
  EXPECT_EQ(same.second, 0);
}

namespace
{
std::vector<std::pair<std::string, std::string>> Codewords(const std::string& key, std::size_t l)
{
  std::vector<std::pair<std::string, std::string>> c;
  for (std::size_t i = 0; i < l; ++i)
    c.push_back({ "L" + std::to_string(i), meshmark::BitsToHex(LicenseeCodeword(key, i, 64)) });
  return c;
}
} // namespace

TEST(Trace, EveryReadingIsAHypothesisAndTheBestCounts)
{
  // Synthetic readings: the first carries nothing of L3, the second is L3's
  // codeword with soft magnitudes 1. The score is the second's, and both
  // readings count for the union bound.
  const std::string key = "trace readings";
  const auto cw = Codewords(key, 8);
  const Bits l3 = ExpectedRawBits(cw[3].second, 64, false);
  std::vector<double> noise(64), match(64);
  for (std::size_t i = 0; i < 64; ++i)
  {
    noise[i] = (i * 7919 % 13) % 2 ? 0.3 : -0.3;
    match[i] = l3[i] ? 1.0 : -1.0;
  }
  const auto alone = ScoreLicensees({ noise }, cw, false);
  const auto both = ScoreLicensees({ noise, match }, cw, false);
  ASSERT_EQ(both.size(), cw.size());
  EXPECT_EQ(alone[3].readings, 1u);
  EXPECT_EQ(both[3].readings, 2u);
  EXPECT_GT(alone[3].p_value, 1e-3);
  EXPECT_NEAR(both[3].p_value, std::ldexp(1.0, -64), 1e-25);
  EXPECT_EQ(both[3].agreeing_bits, 64u);
  for (std::size_t i = 0; i < cw.size(); ++i)
    if (i != 3)
      EXPECT_GT(both[i].p_value, 1e-3) << i; // orthogonal codewords: half the bits
  EXPECT_THROW(ScoreLicensees({}, cw, false), std::invalid_argument);
  EXPECT_THROW(ScoreLicensees({ noise, std::vector<double>(8) }, cw, false), std::invalid_argument);
}

TEST(Trace, AnAveragedCopyIsTracedThroughTheFrameTheExtractionDidNotChoose)
{
  // man.off (e2's skewness 0.009: two sign hypotheses), geodesic-var, the
  // copies of L6 and L10 averaged. Half the strips then read near 0 and,
  // with this key, the extraction's confidence picks the wrong sign of e2:
  // its own reading accuses nobody. The other reading carries the half
  // the two codewords share, and tracing tests both.
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("man.off"));
  const std::string key = "collusion key 1";
  const auto cw = Codewords(key, 50);
  const Marked a = GeodesicEmbedMesh(pd, 1, key, cw[6].second);
  const Marked b = GeodesicEmbedMesh(pd, 1, key, cw[10].second);
  auto avg = MakeStage("average", {});
  avg->SetInputDataObject(1, b.mesh);
  const auto ab = trials::RunStage(avg, a.mesh);
  vtkNew<vtkGeodesicExtract> x;
  x->SetVariant(1);
  x->SetKeyText(key.c_str());
  x->SetNumberOfBits(64);
  x->SetInputData(ab);
  x->Update();
  ASSERT_EQ(x->GetSignHypotheses(), 2);
  ASSERT_EQ(x->GetSoftReadings().size(), 2u);
  EXPECT_EQ(x->GetSoftReadings()[0], x->GetSoft());
  const auto chosen = ScoreLicensees({ x->GetSoft() }, cw, false);
  const auto all = ScoreLicensees(x->GetSoftReadings(), cw, false);
  std::printf("L6 + L10 averaged: chosen reading p %g / %g, every reading p %g / %g\n",
    chosen[6].p_value,
    chosen[10].p_value,
    all[6].p_value,
    all[10].p_value);
  EXPECT_GT(50 * std::min(chosen[6].p_value, chosen[10].p_value), 1e-6);
  const double h = 100; // 50 licensees x 2 readings
  EXPECT_LE(h * std::min(all[6].p_value, all[10].p_value), 1e-6);
  for (std::size_t i = 0; i < cw.size(); ++i)
    if (i != 6 && i != 10)
      EXPECT_GT(h * all[i].p_value, 1e-2) << cw[i].first;
}

TEST(Trace, ReferenceReadingsSetEachBitsThresholdAndScale)
{
  // Bit 0: the original lay at +3.2, beyond the margin, so the pattern's
  // bit 1 left it there and the complement moved it to -1. Bit 1: an
  // ordinary bin (complement's 1 at +1, pattern's 0 at -1). Bit 2: a bin
  // that barely moves (scale floored at 1). Bit 3: not finite.
  const ReferenceReadings refs{ { 3.2, -1.0, 0.1, 1.0 }, { -1.0, 1.0, -0.1, NAN } };
  auto z = StandardizeReading(refs.pattern, refs);
  EXPECT_DOUBLE_EQ(z[0], 1.0);
  EXPECT_DOUBLE_EQ(z[1], -1.0);
  EXPECT_DOUBLE_EQ(z[2], 0.1); // (0.1 - 0) / max(0.1, 1)
  EXPECT_EQ(z[3], 0.0);
  z = StandardizeReading(refs.complement, refs);
  EXPECT_DOUBLE_EQ(z[0], -1.0);
  EXPECT_DOUBLE_EQ(z[1], 1.0);
  // Two copies averaged where their bits differ: midway, so 0, where the
  // blind threshold reads the original's +1.1 at bit 0.
  z = StandardizeReading({ 1.1, 0.0, 0.0, 0.0 }, refs);
  EXPECT_NEAR(z[0], 0.0, 1e-12);
  EXPECT_NEAR(z[1], 0.0, 1e-12);
  EXPECT_THROW(StandardizeReading({ 1.0 }, refs), std::invalid_argument);
  EXPECT_EQ(ReferencePatternHex(8, false), "aa");
  EXPECT_EQ(ReferencePatternHex(8, true), "55");
}

TEST(Trace, ReferenceReadingsTraceAnAveragedChoCopyTheBlindThresholdMisses)
{
  // cow.off, cho-mean, 50 licensees: the copies of L6 and L10 averaged.
  // Where the two codewords differ, a bin whose original lay beyond the
  // margin keeps part of that offset (Cho's embedding leaves it for one
  // bit value), which the blind threshold reads as weight-1 noise. With
  // this key the blind test accuses nobody; standardized with the two
  // reference readings it accuses a colluder, and no innocent comes near.
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  const MethodDescription& cho = GetMethod("cho-mean");
  const std::string key = "collusion key 3";
  const auto cw = Codewords(key, 50);
  const std::string opts = R"({"bits":"64"})";
  auto read = [&](vtkPolyData* m) { return ReadSoftValues(cho, opts, key, "", m); };
  auto ab = [&]
  {
    auto avg = MakeStage("average", {});
    avg->SetInputDataObject(1, trials::Embed(cho, pd, key, cw[10].second, 64, ""));
    return trials::RunStage(avg, trials::Embed(cho, pd, key, cw[6].second, 64, ""));
  }();
  ReferenceReadings refs;
  refs.pattern = read(trials::Embed(cho, pd, key, ReferencePatternHex(64, false), 64, "")).front();
  refs.complement =
    read(trials::Embed(cho, pd, key, ReferencePatternHex(64, true), 64, "")).front();
  const auto blind = ScoreLicensees(read(ab), cw, false);
  const auto informed = ScoreLicensees(read(ab), cw, false, refs);
  std::printf("L6 + L10 averaged on cow: blind p %g / %g, with references %g / %g\n",
    blind[6].p_value,
    blind[10].p_value,
    informed[6].p_value,
    informed[10].p_value);
  const double h = 50.0 * static_cast<double>(informed[6].readings);
  EXPECT_GT(h * std::min(blind[6].p_value, blind[10].p_value), 1e-6);
  EXPECT_LE(h * std::min(informed[6].p_value, informed[10].p_value), 1e-6);
  for (std::size_t i = 0; i < cw.size(); ++i)
    if (i != 6 && i != 10)
      EXPECT_GT(h * informed[i].p_value, 1e-2) << cw[i].first;
}
