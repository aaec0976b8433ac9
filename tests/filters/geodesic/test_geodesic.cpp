// SPDX-License-Identifier: GPL-3.0-or-later
// The geodesic filters (vtkGeodesicSource, vtkGeodesicEmbed, vtkGeodesicExtract):
// the source's stability, round trips, the sign hypothesis, surface preservation.
#include "calibration.h"
#include "cli_support.h"
#include "geodesic_watermark.h"
#include "geometry/fast_marching.h"
#include "geometry/volume_moments.h"
#include "polydata_access.h"
#include "test_attack_helper.h"
#include "test_support.h"
#include "trace.h"
#include "trial_support.h"
#include "vtkChoEmbed.h"
#include "vtkChoExtract.h"
#include "vtkFieldData.h"
#include "vtkGeodesicEmbed.h"
#include "vtkGeodesicExtract.h"
#include "vtkGeodesicSource.h"
#include "vtkNew.h"
#include "vtkSurfaceDistance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

using namespace meshmark;
using meshmark_test::Attack;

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
