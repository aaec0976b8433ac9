// SPDX-License-Identifier: GPL-3.0-or-later
// Benedens normal-bin watermark: embedding (E3), the owner's record (E4),
// registration (R2) and extraction, on real meshes.
#include "attacks/attack_similarity.h"
#include "geometry/normal_orientation.h"
#include "geometry/registration.h"
#include "normal_bins_record.h"
#include "normal_bins_watermark.h"

#include "polydata_access.h"
#include "test_attack_helper.h"
#include "test_support.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkNormalBinning.h"
#include "vtkNormalBinsEmbed.h"
#include "vtkNormalBinsExtract.h"
#include "vtkNormalConsistency.h"

#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"

#include <functional>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace meshmark;

namespace
{
std::string TempPath(const std::string& tag)
{
  return ::testing::TempDir() + "meshmark-normal-bins-" + tag + "-" + std::to_string(getpid());
}

std::string Slurp(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Spit(const std::string& path, const std::string& text)
{
  std::ofstream out(path, std::ios::binary);
  out << text;
}

struct Marked
{
  vtkSmartPointer<vtkPolyData> mesh;
  int unreached = 0;
  std::string record;
};

Marked EmbedNb(vtkPolyData* in,
  const std::string& key,
  const std::string& payload,
  const std::string& record,
  int bits = 64,
  double strength = 0,
  const std::string& avoid = "",
  int bins = 100)
{
  vtkNew<vtkNormalBinsEmbed> e;
  e->SetNumberOfBins(bins);
  e->SetKeyBytes(key);
  e->SetPayloadHex(payload.c_str());
  e->SetNumberOfBits(bits);
  e->SetStrength(strength);
  e->SetRecordFile(record.c_str());
  if (!avoid.empty())
    e->SetAvoidRecordFile(avoid.c_str());
  e->SetInputData(in);
  vtkNew<vtkMeshMarkErrorObserver> obs;
  obs->Watch(e);
  e->Update();
  EXPECT_FALSE(obs->HasError()) << (obs->HasError() ? obs->GetErrors()[0] : "");
  Marked m;
  m.mesh = vtkSmartPointer<vtkPolyData>::New();
  m.mesh->DeepCopy(e->GetOutput());
  m.unreached = e->GetUnreachedBits();
  m.record = e->GetRecordText();
  return m;
}

struct Read
{
  std::string bits, error;
  double residual = 0;
  std::array<double, 16> matrix{};
};

Read ExtractNb(vtkPolyData* in, const std::string& key, const std::string& record, int bits = 64)
{
  vtkNew<vtkNormalBinsExtract> x;
  x->SetKeyBytes(key);
  x->SetNumberOfBits(bits);
  x->SetRecordFile(record.c_str());
  x->SetInputData(in);
  vtkNew<vtkMeshMarkErrorObserver> obs;
  obs->Watch(x);
  x->Update();
  Read r;
  if (obs->HasError())
    r.error = obs->GetErrors()[0];
  r.bits = x->GetBitsString();
  r.residual = x->GetRegistrationResidual();
  r.matrix = x->GetRegistrationMatrix();
  return r;
}

vtkSmartPointer<vtkPolyData> Transformed(vtkPolyData* in, const Similarity& s)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(in);
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double p[3];
    out->GetPoints()->GetPoint(i, p);
    ApplySimilarity(p, 1, s);
    out->GetPoints()->SetPoint(i, p);
  }
  return out;
}

TriMesh ToTriMesh(vtkPolyData* pd)
{
  TriMesh m;
  EXPECT_EQ(TrianglesFromPolyData(pd, m), "");
  return m;
}

// A real mesh with the E1 orientation the method works on.
// A real mesh with the E1 orientation the method works on, and `bins`
// evenly spread bin centres with their radii.
struct Oriented
{
  Oriented(const char* name, std::size_t bins, double degrees)
    : mesh(ToTriMesh(meshmark_test::LoadMesh(meshmark_test::DataPath(name))))
    , tri(OrientByConnectivity(mesh.view()).tri)
    , centres(SpreadCentres(bins))
    , radii(BinRadii(centres, degrees * M_PI / 180))
  {
  }
  TriMeshView view() const
  {
    return { mesh.xyz.data(), mesh.num_vertices(), tri.data(), mesh.num_faces() };
  }
  TriMesh mesh;
  std::vector<Index> tri;
  std::vector<Direction> centres;
  std::vector<double> radii;
};

// Angle (degrees) of the rotation left after registering a copy turned by R.
double ResidualRotationDegrees(const std::array<double, 16>& M, const std::array<double, 9>& R)
{
  // M's linear part is scale * R^T when registration is exact.
  double A[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      double s = 0;
      for (int k = 0; k < 3; ++k)
        s += M[static_cast<std::size_t>(4 * i + k)] * R[static_cast<std::size_t>(3 * k + j)];
      A[3 * i + j] = s;
    }
  const double scale =
    std::cbrt(A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
              A[2] * (A[3] * A[7] - A[4] * A[6]));
  const double tr = (A[0] + A[4] + A[8]) / scale;
  return std::acos(std::clamp((tr - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
}
} // namespace

class NormalBinRoundTrip : public ::testing::TestWithParam<const char*>
{
};

TEST_P(NormalBinRoundTrip, ReadsEveryBitBackAlsoAfterASimilarityAndReordering)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(GetParam()));
  const std::string key = std::string("round trip ") + GetParam();
  const std::string payload = meshmark_test::RandomPayload(11, 64);
  const std::string record = TempPath("roundtrip");
  const Marked m = EmbedNb(pd, key, payload, record);
  EXPECT_EQ(m.unreached, 0);
  const std::string want = meshmark_test::HexToBitString(payload, 64);
  const Read clean = ExtractNb(m.mesh, key, record);
  ASSERT_EQ(clean.error, "");
  EXPECT_EQ(meshmark_test::Ber(clean.bits, want), 0.0) << GetParam();
  for (std::uint64_t seed : { 3, 4 })
  {
    const Similarity s = DrawSimilarity(seed, 1.0);
    auto moved = Transformed(m.mesh, s);
    const Read r = ExtractNb(moved, key, record);
    ASSERT_EQ(r.error, "");
    std::printf("%s similarity %llu: residual %.2e of the diagonal, rotation left %.4f deg\n",
      GetParam(),
      static_cast<unsigned long long>(seed),
      r.residual,
      ResidualRotationDegrees(r.matrix, s.rotation));
    EXPECT_EQ(meshmark_test::Ber(r.bits, want), 0.0) << GetParam() << " seed " << seed;
    EXPECT_LT(ResidualRotationDegrees(r.matrix, s.rotation), 0.5);
  }
  auto reordered = meshmark_test::Attack(m.mesh, "reorder", 5);
  const Read r = ExtractNb(reordered, key, record);
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(meshmark_test::Ber(r.bits, want), 0.0) << GetParam() << " reordered";
  std::remove(record.c_str());
}

INSTANTIATE_TEST_SUITE_P(RealMeshes,
  NormalBinRoundTrip,
  ::testing::Values("bunny00.off", "camel.off", "cow.off", "elephant.off"),
  [](const auto& info)
  {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

class Registration : public ::testing::TestWithParam<const char*>
{
};

TEST_P(Registration, BringsTransformedAndAttackedCopiesBackWithinHalfADegree)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(GetParam()));
  const TriMesh original = ToTriMesh(pd);
  const RegistrationReference ref = MakeRegistrationReference(original.view());
  for (const char* attack : { "none", "noise:0.1", "simplify:50" })
  {
    auto attacked = std::string(attack) == "none" ? pd : meshmark_test::Attack(pd, attack);
    for (std::uint64_t seed : { 1, 2, 3 })
    {
      const Similarity s = DrawSimilarity(seed, 1.0);
      const TriMesh t = ToTriMesh(Transformed(attacked, s));
      const RegistrationResult r = RegisterToReference(t.view(), ref);
      const double angle = ResidualRotationDegrees(r.matrix, s.rotation);
      std::printf("%s %s seed %llu: %d hypotheses, %d ICP iterations, residual %.3e, "
                  "rotation left %.4f deg, scale error %.2e\n",
        GetParam(),
        attack,
        static_cast<unsigned long long>(seed),
        r.hypotheses,
        r.iterations,
        r.residual,
        angle,
        r.scale * s.scale - 1);
      EXPECT_LT(angle, 0.5) << GetParam() << " " << attack << " seed " << seed;
      EXPECT_LT(std::fabs(r.scale * s.scale - 1), 0.005);
      EXPECT_LT(r.residual, 0.002);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RealMeshes,
  Registration,
  ::testing::Values("armadillo.off", "bunny00.off", "camel.off"),
  [](const auto& info)
  {
    std::string n = info.param;
    return n.substr(0, n.find('.'));
  });

TEST(NormalBinRecord, HoldsAllBinsNeverTheKeyAndRejectsBadRecords)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  const std::string key = "the-owner's-secret-key-0123";
  const std::string record = TempPath("record");
  const Marked m = EmbedNb(pd, key, meshmark_test::RandomPayload(5, 32), record, 32);
  const std::string text = Slurp(record);
  ASSERT_EQ(text, m.record);
  EXPECT_EQ(text.find(key), std::string::npos);
  const NormalBinRecord rec = ReadNormalBinRecord(text, key);
  EXPECT_EQ(rec.layout.centres.size(), 100u); // all candidates, not the 32 used
  EXPECT_EQ(rec.bits, 32u);
  EXPECT_GT(rec.reference.points.size(), 3000u);

  // Another key, an edited number, a truncated file, no file.
  EXPECT_THROW(ReadNormalBinRecord(text, "another key"), InputError);
  std::string edited = text;
  const auto at = edited.find("\"radius\":");
  ASSERT_NE(at, std::string::npos);
  edited[edited.find_first_of("0123456789", at)] ^= 1; // one digit changed
  EXPECT_THROW(ReadNormalBinRecord(edited, key), InputError);
  EXPECT_THROW(ReadNormalBinRecord(text.substr(0, text.size() / 2), key), InputError);
  const std::string bad = TempPath("record-edited");
  Spit(bad, edited);
  EXPECT_NE(ExtractNb(m.mesh, key, bad, 32).error.find("does not authenticate"), std::string::npos);
  EXPECT_NE(
    ExtractNb(m.mesh, key, bad + "-missing", 32).error.find("cannot open"), std::string::npos);
  const Read wrongKey = ExtractNb(m.mesh, "another key", record, 32);
  EXPECT_NE(wrongKey.error, "");
  EXPECT_EQ(wrongKey.bits, ""); // no bits, not wrong bits

  // Re-signed with the right key, but holding values no writer makes: a
  // zero radius, a negative scale, axes that are not orthonormal, a bit
  // count over the bins.
  EXPECT_NO_THROW(ReadNormalBinRecord(ResignNormalBinRecord(text, key), key));
  const std::vector<std::function<void(nlohmann::json&)>> forgeries = {
    [](nlohmann::json& j) { j["bins"][0]["radius"] = 0.0; },
    [](nlohmann::json& j) { j["bins"][0]["radius"] = 2.0; },
    [](nlohmann::json& j) {
      j["bins"][0]["centre"] = { 0.0, 0.0, 0.0 };
    },
    [](nlohmann::json& j) { j["registration"]["scale"] = -1.0; },
    [](nlohmann::json& j) { j["registration"]["axes"][1] = j["registration"]["axes"][0]; },
    [](nlohmann::json& j) { j["bits"] = 1000; },
  };
  for (std::size_t f = 0; f < forgeries.size(); ++f)
  {
    nlohmann::json j = nlohmann::json::parse(text);
    forgeries[f](j);
    EXPECT_THROW(ReadNormalBinRecord(ResignNormalBinRecord(j.dump(), key), key), InputError)
      << "forgery " << f;
  }

  // A mesh the record is not for.
  auto other = meshmark_test::LoadMesh(meshmark_test::DataPath("camel.off"));
  const Read mismatch = ExtractNb(other, key, record, 32);
  EXPECT_NE(mismatch.error.find("does not match the record"), std::string::npos) << mismatch.error;
  std::remove(record.c_str());
  std::remove(bad.c_str());
}

TEST(NormalBinLayout, EqualRegionsPutEveryCentreOfMassOnTheYAxis)
{
  const Oriented om("bunny00.off", 32, 20);
  const TriMeshView v = om.view();
  const auto& centres = om.centres;
  const auto& radii = om.radii;
  const NormalBinLayout plain = MakeNormalBinLayout(v, centres, radii, false, false, {});
  const NormalBinLayout equal = MakeNormalBinLayout(v, centres, radii, false, true, {});
  for (std::size_t b = 0; b < centres.size(); ++b)
  {
    if (!plain.faces[b])
      continue;
    EXPECT_NEAR(equal.com[b][0], 0.0, 1e-12);
    // A rotation about the centre: the distance of the centre of mass stays.
    EXPECT_NEAR(std::hypot(equal.com[b][0], equal.com[b][1]),
      std::hypot(plain.com[b][0], plain.com[b][1]),
      1e-12);
    EXPECT_GE(equal.com[b][1], 0.0);
  }
}

TEST(NormalBinEmbed, KeepsTheConstraintsAndIsDeterministic)
{
  const Oriented om("cow.off", 100, 10);
  const TriMesh& m = om.mesh;
  const TriMeshView v = om.view();
  const auto& centres = om.centres;
  const auto& radii = om.radii;
  const NormalBinLayout L = MakeNormalBinLayout(v, centres, radii, false, false, {});
  const auto selected = SelectEligibleBins("k", L.eligible, 48);
  std::vector<unsigned char> bits(48);
  for (std::size_t i = 0; i < bits.size(); ++i)
    bits[i] = static_cast<unsigned char>((i * 7 + 3) % 2);
  NormalBinOptions opt;
  opt.scale_constraints = false;
  const NormalBinEmbedResult a = NormalBinEmbed(v, L, selected, bits, opt);
  const NormalBinEmbedResult b = NormalBinEmbed(v, L, selected, bits, opt);
  EXPECT_EQ(a.xyz, b.xyz);
  EXPECT_EQ(a.unreached, 0u);
  for (double s : a.shift)
    EXPECT_GT(s, 0.0);
  // Normals: outside the marked bins within alpha, inside within beta and
  // still in their bin; vertices without a marked face do not move.
  const FaceNormals n0 = ComputeFaceNormals(v);
  const TriMeshView w{ a.xyz.data(), m.num_vertices(), om.tri.data(), m.num_faces() };
  const FaceNormals n1 = ComputeFaceNormals(w);
  const auto bin0 = AssignToBins(n0.normal, centres, radii);
  std::vector<char> marked(centres.size(), 0);
  for (std::size_t s : selected)
    marked[s] = 1;
  double worstOut = 0, worstIn = 0;
  for (std::size_t f = 0; f < m.num_faces(); ++f)
  {
    double d = 0;
    for (int k = 0; k < 3; ++k)
      d += n0.normal[3 * f + k] * n1.normal[3 * f + k];
    const double turn = std::acos(std::clamp(d, -1.0, 1.0)) * 180 / M_PI;
    if (bin0[f] >= 0 && marked[static_cast<std::size_t>(bin0[f])])
    {
      worstIn = std::max(worstIn, turn);
      EXPECT_EQ(a.face_bin[f], bin0[f]);
    }
    else
      worstOut = std::max(worstOut, turn);
  }
  std::printf("cow: %zu of %zu vertices optimised, %zu evaluations; largest turn %.3f deg "
              "outside, %.3f deg inside the marked bins\n",
    a.optimised_vertices,
    m.num_vertices(),
    a.evaluations,
    worstOut,
    worstIn);
  EXPECT_LE(worstOut, 5.0 + 1e-9);
  EXPECT_LE(worstIn, 10.0 + 1e-9);
  for (std::size_t i = 0; i < m.num_vertices(); ++i)
    if (a.vertex_bin[i] < 0)
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(a.xyz[3 * i + k], m.xyz[3 * i + k]);
}

TEST(NormalBinLayout, StableBinsAndAvoidedBinsAreNotEligible)
{
  const Oriented om("cow.off", 100, 10);
  const TriMeshView v = om.view();
  const auto& centres = om.centres;
  const auto& radii = om.radii;
  const NormalBinLayout all = MakeNormalBinLayout(v, centres, radii, false, false, {});
  BinEligibility stable;
  stable.prefer_stable = true;
  const NormalBinLayout st = MakeNormalBinLayout(v, centres, radii, false, false, stable);
  BinEligibility avoid;
  avoid.avoid_centres = SpreadCentres(16);
  avoid.avoid_radii = BinRadii(avoid.avoid_centres, 10 * M_PI / 180);
  const NormalBinLayout av = MakeNormalBinLayout(v, centres, radii, false, false, avoid);
  std::size_t nAll = 0, nStable = 0, nAvoid = 0;
  for (std::size_t b = 0; b < centres.size(); ++b)
  {
    nAll += all.eligible[b];
    nStable += st.eligible[b];
    nAvoid += av.eligible[b];
    EXPECT_EQ(all.eligible[b] != 0, all.faces[b] > 0);
    if (st.eligible[b])
      EXPECT_GE(st.faces[b], stable.min_faces);
    if (av.eligible[b])
      for (std::size_t k = 0; k < avoid.avoid_centres.size(); ++k)
      {
        const auto& a = centres[b];
        const auto& c = avoid.avoid_centres[k];
        const double angle =
          std::acos(std::clamp(a[0] * c[0] + a[1] * c[1] + a[2] * c[2], -1.0, 1.0));
        EXPECT_GE(angle, radii[b] + avoid.avoid_radii[k]);
      }
  }
  std::printf("cow, 100 bins of 10 deg: %zu non-empty, %zu stable, %zu clear of 16 other bins\n",
    nAll,
    nStable,
    nAvoid);
  EXPECT_LT(nStable, nAll);
  EXPECT_GT(nStable, 20u);
  EXPECT_LT(nAvoid, nAll);
  EXPECT_GT(nAvoid, 30u);
}

TEST(NormalBinMarks, ASecondMarkReadsBackAndTheFirstSurvivesIt)
{
  // The paper's producer and reseller: mark A, then mark B with another key
  // into A's output, its bins kept off A's (and, for comparison, not).
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("camel.off"));
  const std::string ra = TempPath("mark-a"), rb = TempPath("mark-b");
  const std::string pa = "c0fe", pb = "5eed";
  const Marked a = EmbedNb(pd, "producer", pa, ra, 16, 0, "", 16);
  for (bool avoid : { false, true })
  {
    const Marked b = EmbedNb(a.mesh, "reseller", pb, rb, 16, 0, avoid ? ra : "", 100);
    const Read readA = ExtractNb(b.mesh, "producer", ra, 16);
    const Read readB = ExtractNb(b.mesh, "reseller", rb, 16);
    ASSERT_EQ(readA.error, "");
    ASSERT_EQ(readB.error, "");
    const double berA = meshmark_test::Ber(readA.bits, meshmark_test::HexToBitString(pa, 16));
    const double berB = meshmark_test::Ber(readB.bits, meshmark_test::HexToBitString(pb, 16));
    std::printf("camel, B %s A's bins: BER of A %.4f, of B %.4f\n",
      avoid ? "avoiding" : "overlapping",
      berA,
      berB);
    EXPECT_EQ(berB, 0.0);
    if (avoid)
      EXPECT_LE(berA, 0.05);
  }
  std::remove(ra.c_str());
  std::remove(rb.c_str());
}

TEST(NormalBinLayout, TheBinningStageShowsTheBinsTheEmbeddingMarks)
{
  // vtkNormalBinning's BinSelectedOrder (for ParaView) and the record's
  // eligibility with the key: the same bins in the same order, also when
  // small bins are left out (teapot.js has bins of 1 to 3 faces).
  for (const char* name : { "bunny00.off", "teapot.js" })
  {
    auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath(name));
    const std::string record = TempPath("binning");
    EmbedNb(pd, "shown", meshmark_test::RandomPayload(3, 64), record);
    const NormalBinRecord rec = ReadNormalBinRecord(Slurp(record), "shown");
    const auto selected = SelectEligibleBins("shown", rec.layout.eligible, 64);
    vtkNew<vtkNormalConsistency> orient;
    orient->SetInputData(pd);
    vtkNew<vtkNormalBinning> bins;
    bins->SetInputConnection(orient->GetOutputPort());
    bins->SetCentres(vtkNormalBinning::SPREAD);
    bins->SetNumberOfBins(100);
    bins->SetRadiusDegrees(10);
    bins->SetSelectedBins(64);
    bins->SetKeyText("shown");
    bins->Update();
    vtkDataArray* order = bins->GetOutput(1)->GetPointData()->GetArray("BinSelectedOrder");
    vtkDataArray* eligible = bins->GetOutput(1)->GetPointData()->GetArray("BinEligible");
    ASSERT_NE(order, nullptr);
    ASSERT_NE(eligible, nullptr);
    std::size_t ineligible = 0;
    for (vtkIdType b = 0; b < 100; ++b)
    {
      EXPECT_EQ(eligible->GetComponent(b, 0) != 0, rec.layout.eligible[b] != 0) << name << " " << b;
      ineligible += rec.layout.eligible[b] == 0;
    }
    for (std::size_t i = 0; i < selected.size(); ++i)
      EXPECT_EQ(order->GetComponent(static_cast<vtkIdType>(selected[i]), 0), static_cast<double>(i))
        << name << " bit " << i;
    std::printf("%s: %zu of 100 bins not eligible\n", name, ineligible);
    std::remove(record.c_str());
  }
}

TEST(PrivateEmbed, WithoutARecordFileFailsUnlessTheRecordIsKeptInMemory)
{
  // The ParaView user's case: an embedding that would lose the owner's
  // record (and with it every later extraction) fails, with an error
  // naming the property, and gives no mesh.
  vtkSmartPointer<vtkPolyData> in = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  vtkNew<vtkNormalBinsEmbed> e;
  e->SetKeyBytes("no record key");
  e->SetPayloadHex("0123456789abcdef");
  e->SetInputData(in);
  vtkNew<vtkMeshMarkErrorObserver> obs;
  obs->Watch(e);
  e->Update();
  ASSERT_TRUE(obs->HasError());
  EXPECT_NE(obs->GetErrors()[0].find("RecordFile"), std::string::npos) << obs->GetErrors()[0];
  EXPECT_EQ(e->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_TRUE(e->GetRecordText().empty());
  // A C++ caller that keeps the record itself.
  vtkNew<vtkMeshMarkErrorObserver> ok;
  e->RecordInMemoryOn();
  ok->Watch(e);
  e->Update();
  EXPECT_FALSE(ok->HasError()) << (ok->HasError() ? ok->GetErrors()[0] : "");
  EXPECT_EQ(e->GetOutput()->GetNumberOfPoints(), in->GetNumberOfPoints());
  EXPECT_FALSE(e->GetRecordText().empty());
}
