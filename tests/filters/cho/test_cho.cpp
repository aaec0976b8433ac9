// SPDX-License-Identifier: GPL-3.0-or-later
// The Cho et al. 2007 baseline end to end through its VTK filters, on real
// fetched meshes and a synthetic shape.
#include "test_support.h"

#include "vtkCellData.h"
#include "vtkChoEmbed.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkNoiseAttack.h"
#include "vtkPointData.h"
#include "vtkReorderAttack.h"
#include "vtkSMPTools.h"
#include "vtkSimilarityAttack.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <iostream>

using namespace meshmark_test;

namespace
{
vtkSmartPointer<vtkPolyData> Mesh(const std::string& name)
{
  if (name == "bumpy-sphere")
    return MakeBumpySphere(5); // 10,242 vertices
  return LoadMesh(DataPath(name));
}

template<typename Attack>
vtkSmartPointer<vtkPolyData> Attacked(vtkPolyData* in, std::uint64_t seed)
{
  vtkNew<Attack> a;
  a->SetSeed(seed);
  a->SetInputData(in);
  a->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(a->GetOutput());
  return out;
}

struct Case
{
  std::string mesh;
  std::string method;
  bool area_weighted;
};

// Short printed values keep CTest's test names readable.
void PrintTo(const Case& c, std::ostream* os)
{
  *os << c.mesh << " " << c.method << (c.area_weighted ? " area-weighted" : "");
}

std::string CaseName(const testing::TestParamInfo<Case>& info)
{
  std::string n =
    info.param.mesh + "_" + info.param.method + (info.param.area_weighted ? "_area" : "");
  for (auto& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c)))
      c = '_';
  return n;
}

class ChoRoundTrip : public testing::TestWithParam<Case>
{
};

TEST_P(ChoRoundTrip, CleanCopyGivesBerZero)
{
  const Case c = GetParam();
  auto mesh = Mesh(c.mesh);
  MarkSettings s;
  s.method = c.method;
  s.area_weighted = c.area_weighted;
  const std::string payload = RandomPayload(11, 64);
  auto marked = Embed(mesh, s, payload);
  const double d = RmsVertexDisplacementPercent(mesh, marked);
  std::cout << c.mesh << " " << c.method << (c.area_weighted ? " area-weighted" : "")
            << ": vertex RMS displacement " << d << " % of the bbox diagonal\n";
  EXPECT_GT(d, 0.0);
  EXPECT_LT(d, 0.1);
  EXPECT_EQ(Ber(Extract(marked, s).bits, HexToBitString(payload, 64)), 0.0);
}

TEST_P(ChoRoundTrip, SurvivesSimilarityTransform)
{
  const Case c = GetParam();
  auto mesh = Mesh(c.mesh);
  MarkSettings s;
  s.method = c.method;
  s.area_weighted = c.area_weighted;
  const std::string payload = RandomPayload(12, 64);
  auto marked = Embed(mesh, s, payload);
  for (std::uint64_t seed : { 1u, 2u, 3u })
  {
    auto moved = Attacked<vtkSimilarityAttack>(marked, seed);
    double p[3], q[3];
    marked->GetPoint(0, p);
    moved->GetPoint(0, q);
    ASSERT_GT(std::fabs(p[0] - q[0]) + std::fabs(p[1] - q[1]) + std::fabs(p[2] - q[2]), 1e-3)
      << "the similarity attack did not move the mesh";
    EXPECT_EQ(Ber(Extract(moved, s).bits, HexToBitString(payload, 64)), 0.0) << "seed " << seed;
  }
}

TEST_P(ChoRoundTrip, SurvivesReordering)
{
  const Case c = GetParam();
  auto mesh = Mesh(c.mesh);
  MarkSettings s;
  s.method = c.method;
  s.area_weighted = c.area_weighted;
  const std::string payload = RandomPayload(13, 64);
  auto marked = Embed(mesh, s, payload);
  auto shuffled = Attacked<vtkReorderAttack>(marked, 5);
  double p[3], q[3];
  marked->GetPoint(0, p);
  shuffled->GetPoint(0, q);
  ASSERT_NE(p[0], q[0]) << "the reordering attack left vertex 0 in place";
  EXPECT_EQ(Ber(Extract(shuffled, s).bits, HexToBitString(payload, 64)), 0.0);
}

INSTANTIATE_TEST_SUITE_P(RealAndSynthetic,
  ChoRoundTrip,
  testing::Values(Case{ "armadillo.off", "cho-mean", false },
    Case{ "armadillo.off", "cho-var", false },
    Case{ "bunny00.off", "cho-mean", false },
    Case{ "bunny00.off", "cho-var", false },
    Case{ "camel.off", "cho-mean", false },
    Case{ "camel.off", "cho-var", false },
    Case{ "cow.off", "cho-mean", false },
    Case{ "cow.off", "cho-var", false },
    Case{ "bunny.js", "cho-mean", false },
    Case{ "dragon_vrip_res3.ply.gz", "cho-var", false },
    Case{ "dragon_vrip_res3.ply.gz", "cho-mean", true },
    Case{ "fandisk.off", "cho-var", false },
    Case{ "bumpy-sphere", "cho-mean", false },
    Case{ "bumpy-sphere", "cho-var", false },
    Case{ "armadillo.off", "cho-mean", true },
    Case{ "bunny00.off", "cho-var", true },
    Case{ "bumpy-sphere", "cho-mean", true },
    Case{ "cow.off", "cho-var", true }),
  CaseName);

// Uniform noise of 0.1 % of the mean vertex-centroid distance. Strengths:
// alpha = 0.02 for method I and 0.05 for method II (whose displacement is
// smaller at equal alpha); the distortion reached is printed.
struct NoiseCase
{
  std::string mesh, method;
  double strength;
};

void PrintTo(const NoiseCase& c, std::ostream* os)
{
  *os << c.mesh << " " << c.method << " alpha " << c.strength;
}

class ChoNoise : public testing::TestWithParam<NoiseCase>
{
};

TEST_P(ChoNoise, UniformNoise0p1PercentBerAtMost0p15)
{
  const NoiseCase c = GetParam();
  auto mesh = Mesh(c.mesh);
  MarkSettings s;
  s.method = c.method;
  s.strength = c.strength;
  double total = 0;
  const int trials = 3;
  for (int t = 0; t < trials; ++t)
  {
    s.key = "noise trial " + std::to_string(t);
    const std::string payload = RandomPayload(100 + static_cast<std::uint64_t>(t), 64);
    auto marked = Embed(mesh, s, payload);
    vtkNew<vtkNoiseAttack> noise;
    noise->SetAmplitude(0.1);
    noise->SetSeed(static_cast<vtkTypeUInt64>(t));
    noise->SetInputData(marked);
    noise->Update();
    const double ber = Ber(Extract(noise->GetOutput(), s).bits, HexToBitString(payload, 64));
    std::cout << c.mesh << " " << c.method << " alpha=" << c.strength
              << ": embedding distortion (vertex RMS) "
              << RmsVertexDisplacementPercent(mesh, marked)
              << " % of bbox diagonal; BER after noise 0.1 % = " << ber << "\n";
    total += ber;
  }
  EXPECT_LE(total / trials, 0.15);
}

INSTANTIATE_TEST_SUITE_P(RealMeshes,
  ChoNoise,
  testing::Values(NoiseCase{ "armadillo.off", "cho-mean", 0.02 },
    NoiseCase{ "bunny00.off", "cho-mean", 0.02 },
    NoiseCase{ "man.off", "cho-mean", 0.02 },
    NoiseCase{ "armadillo.off", "cho-var", 0.05 },
    NoiseCase{ "bunny00.off", "cho-var", 0.05 },
    NoiseCase{ "bumpy-sphere", "cho-mean", 0.02 }),
  [](const testing::TestParamInfo<NoiseCase>& i)
  {
    std::string n = i.param.mesh + "_" + i.param.method;
    for (auto& ch : n)
      if (!std::isalnum(static_cast<unsigned char>(ch)))
        ch = '_';
    return n;
  });

// Without the key the bits read as noise, whatever the payload.
class ChoWrongKey : public testing::TestWithParam<std::string>
{
};

TEST_P(ChoWrongKey, MeanBerOverTwentyWrongKeysIsNearOneHalf)
{
  auto mesh = Mesh("armadillo.off");
  MarkSettings s;
  s.method = GetParam();
  for (const bool zero : { false, true })
  {
    const std::string payload = zero ? std::string(16, '0') : RandomPayload(7, 64);
    auto marked = Embed(mesh, s, payload);
    double sum = 0;
    for (int k = 0; k < 20; ++k)
    {
      MarkSettings wrong = s;
      wrong.key = "wrong key " + std::to_string(k);
      sum += Ber(Extract(marked, wrong).bits, HexToBitString(payload, 64));
    }
    const double mean = sum / 20;
    std::cout << s.method << (zero ? " all-zero" : " random")
              << " payload: mean BER over 20 wrong keys " << mean << "\n";
    EXPECT_GE(mean, 0.4);
    EXPECT_LE(mean, 0.6);
  }
}

INSTANTIATE_TEST_SUITE_P(BothMethods,
  ChoWrongKey,
  testing::Values("cho-mean", "cho-var"),
  [](const testing::TestParamInfo<std::string>& i)
  { return i.param == "cho-mean" ? std::string("mean") : std::string("var"); });

TEST(ChoOutput, CarriesNoArrayBeyondTheInput)
{
  auto mesh = Mesh("cow.off");
  vtkNew<vtkDoubleArray> temp;
  temp->SetName("Temperature");
  temp->SetNumberOfValues(mesh->GetNumberOfPoints());
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
    temp->SetValue(i, static_cast<double>(i));
  mesh->GetPointData()->AddArray(temp);
  vtkNew<vtkIntArray> label;
  label->SetName("Label");
  label->SetNumberOfValues(mesh->GetNumberOfCells());
  label->Fill(3);
  mesh->GetCellData()->AddArray(label);

  MarkSettings s;
  vtkNew<vtkChoEmbed> e;
  e->SetKeyBytes(s.key);
  e->SetPayloadHex(RandomPayload(3, 64).c_str());
  e->SetDiagnostics(true);
  e->SetInputData(mesh);
  e->Update();
  vtkPolyData* out = e->GetOutput(0);
  auto names = [](vtkFieldData* fd)
  {
    std::vector<std::string> n;
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i)
      n.push_back(fd->GetArrayName(i) ? fd->GetArrayName(i) : "");
    return n;
  };
  EXPECT_EQ(names(out->GetPointData()), names(mesh->GetPointData()));
  EXPECT_EQ(names(out->GetCellData()), names(mesh->GetCellData()));
  EXPECT_EQ(out->GetFieldData()->GetNumberOfArrays(), mesh->GetFieldData()->GetNumberOfArrays());
  EXPECT_EQ(out->GetNumberOfPoints(), mesh->GetNumberOfPoints());
  EXPECT_EQ(out->GetNumberOfPolys(), mesh->GetNumberOfPolys());
  // The diagnostics port does have the inspection arrays.
  vtkPolyData* diag = e->GetOutput(1);
  EXPECT_NE(diag->GetPointData()->GetArray("BinId"), nullptr);
  EXPECT_NE(diag->GetPointData()->GetArray("Displacement"), nullptr);
  EXPECT_NE(diag->GetFieldData()->GetAbstractArray("WatermarkMethod"), nullptr);
}

TEST(ChoDeterminism, SameOutputOnOneAndTwoThreads)
{
  auto mesh = Mesh("bunny00.off");
  MarkSettings s;
  const std::string payload = RandomPayload(21, 64);
  vtkSMPTools::Initialize(1);
  auto a = Embed(mesh, s, payload);
  vtkSMPTools::Initialize(2);
  auto b = Embed(mesh, s, payload);
  auto c = Embed(mesh, s, payload);
  vtkSMPTools::Initialize(0);
  ASSERT_EQ(a->GetNumberOfPoints(), b->GetNumberOfPoints());
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3], r[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    c->GetPoint(i, r);
    ASSERT_TRUE(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]) << "vertex " << i;
    ASSERT_TRUE(r[0] == q[0] && r[1] == q[1] && r[2] == q[2]) << "vertex " << i;
  }
}

// A bin that holds no vertex cannot carry its bit: the method's known
// limit on meshes whose vertex norms leave gaps (elephant-with-holes has one
// empty bin out of 64). The embedding says so rather than failing silently.
TEST(ChoLimits, EmptyBinIsReportedAsUnreached)
{
  auto mesh = Mesh("elephant-with-holes.off");
  vtkNew<vtkChoEmbed> e;
  e->SetVariant(vtkChoEmbed::VARIANCE);
  // The bins do not depend on the key; which passes run does, a little
  // (a near-empty bin can gain a vertex when the centre drifts).
  e->SetKeyBytes("test key");
  e->SetPayloadHex("0123456789abcdef");
  e->SetInputData(mesh);
  e->Update();
  EXPECT_GE(e->GetUnreachedBits(), 1);
  EXPECT_LE(e->GetUnreachedBits(), 3);
  auto bunny = Mesh("bunny00.off");
  e->SetInputData(bunny);
  e->Update();
  EXPECT_EQ(e->GetUnreachedBits(), 0);
}

// Soft-decision decoding recovers the payload at raw bit error rates near
// 0.1 (alpha 0.04 with 172 bits moves vertices less than alpha 0.02 with 64).
TEST(ChoErrorCorrection, DecodesThroughNoiseThatBreaksRawBits)
{
  auto mesh = Mesh("armadillo.off");
  MarkSettings s;
  s.strength = 0.04;
  s.ecc = true;
  s.bits = 172; // 64 payload bits + CRC-16 + tail, rate 1/2
  const std::string payload = RandomPayload(31, 64);
  auto marked = Embed(mesh, s, payload);
  Extraction clean = Extract(marked, s);
  EXPECT_TRUE(clean.decoded_ok);
  EXPECT_EQ(clean.payload, payload);
  vtkNew<vtkNoiseAttack> noise;
  noise->SetAmplitude(0.1);
  noise->SetSeed(4);
  noise->SetInputData(marked);
  noise->Update();
  Extraction noisy = Extract(noise->GetOutput(), s);
  // The clean copy reads back every coded bit, so this is the raw BER.
  const double rawBer = Ber(noisy.bits, clean.bits);
  std::cout << "ECC: raw BER after noise 0.1 % = " << rawBer << " over " << s.bits << " bits\n";
  EXPECT_GT(rawBer, 0.0) << "the noise did not break any raw bit: the test shows nothing";
  MarkSettings wrongKey = s;
  wrongKey.key = "not the key";
  EXPECT_FALSE(Extract(marked, wrongKey).decoded_ok);
  EXPECT_TRUE(noisy.decoded_ok);
  EXPECT_EQ(noisy.payload, payload);
}
} // namespace

// Read with wrong keys, a marked copy agrees with the true payload as
// chance does: the matches follow Binomial(N, 1/2) (chi-squared over 1,000
// keys), so a wrong key learns nothing of the payload.
TEST(KeyHygiene, WrongKeysMatchThePayloadAsCoinFlips)
{
  auto cow = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  meshmark_test::MarkSettings s;
  s.key = "the right key";
  const std::string payload = meshmark_test::RandomPayload(11, 64);
  auto marked = meshmark_test::Embed(cow, s, payload);
  const std::string want = meshmark_test::HexToBitString(payload, 64);
  ASSERT_LE(meshmark_test::Ber(meshmark_test::Extract(marked, s).bits, want),
    0.05); // the right key reads it
  // Classes of the match count k with expected counts >= 5 at 1,000 keys.
  const int edges[] = { 0, 25, 27, 29, 30, 31, 32, 33, 34, 35, 37, 39, 65 };
  const int classes = static_cast<int>(sizeof edges / sizeof edges[0]) - 1;
  std::vector<double> observed(static_cast<std::size_t>(classes), 0.0);
  const int keys = 1000;
  for (int k = 0; k < keys; ++k)
  {
    s.key = "wrong key " + std::to_string(k);
    const std::string got = meshmark_test::Extract(marked, s).bits;
    int matches = 0;
    for (std::size_t i = 0; i < want.size(); ++i)
      matches += got[i] == want[i];
    for (int c = 0; c < classes; ++c)
      if (matches >= edges[c] && matches < edges[c + 1])
        observed[static_cast<std::size_t>(c)] += 1;
  }
  double chi2 = 0;
  for (int c = 0; c < classes; ++c)
  {
    double p = 0;
    for (int m = edges[c]; m < edges[c + 1]; ++m)
      p += std::exp(
        std::lgamma(65.0) - std::lgamma(m + 1.0) - std::lgamma(65.0 - m) - 64 * std::log(2.0));
    const double e = keys * p;
    chi2 +=
      (observed[static_cast<std::size_t>(c)] - e) * (observed[static_cast<std::size_t>(c)] - e) / e;
  }
  // 11 degrees of freedom: P[chi2 > 31.3] = 0.001.
  EXPECT_LT(chi2, 31.3) << "the matches with wrong keys are not Binomial(64, 1/2)";
}
