// SPDX-License-Identifier: GPL-3.0-or-later
// Tracing (batch/trace.h): hypotheses, averaged copies, reference readings.
#include "calibration.h"
#include "cli_support.h"
#include "crypto/detection.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "geometry/triangle_bvh.h"
#include "pipeline.h"
#include "polydata_access.h"
#include "test_support.h"
#include "trace.h"
#include "trial_support.h"
#include "vtkGeodesicExtract.h"
#include "vtkNew.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace meshmark;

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
  const MethodDescription& var = GetMethod("geodesic-var");
  const auto a = trials::Embed(var, pd, key, cw[6].second, 64, "");
  const auto b = trials::Embed(var, pd, key, cw[10].second, 64, "");
  auto avg = MakeStage("average", {});
  avg->SetInputDataObject(1, b);
  const auto ab = trials::RunStage(avg, a);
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

// The registry's shape text: the moments, box and pose samples of a real
// mesh come back from it (the samples to the six digits kept, on the
// mesh's surface, within its box).
TEST(ShapeSummary, PoseRoundTripsThroughTheRegistryText)
{
  auto pd = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  const ShapeSummary s = SummarizeShape(pd);
  ASSERT_EQ(s.box.size(), 6u);
  ASSERT_EQ(s.samples.size(), 3 * kPoseSamples);
  const ShapeSummary t = ShapeSummary::FromJson(s.DescriptorJson());
  EXPECT_EQ(t.descriptor, s.descriptor);
  ASSERT_EQ(t.box.size(), 6u);
  ASSERT_EQ(t.samples.size(), s.samples.size());
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(t.box[i], s.box[i], 1e-5 * s.diagonal);
  const TriMesh mesh = meshmark_test::TriMeshOf(pd);
  const TriangleBvh bvh(mesh.view());
  for (std::size_t i = 0; i < s.samples.size(); ++i)
  {
    EXPECT_NEAR(t.samples[i], s.samples[i], 1e-5 * s.diagonal);
    EXPECT_GE(t.samples[i], s.box[i % 3] - 1e-5 * s.diagonal);
    EXPECT_LE(t.samples[i], s.box[i % 3 + 3] + 1e-5 * s.diagonal);
  }
  for (std::size_t i = 0; i < kPoseSamples; ++i)
    EXPECT_LT(bvh.Closest(&t.samples[3 * i]).distance, 1e-5 * s.diagonal) << "sample " << i;
}

// Registries written before the pose hold the descriptor array alone; a
// damaged or hostile text leaves the parts it spoils empty.
TEST(ShapeSummary, OldAndDamagedShapeTexts)
{
  const ShapeSummary old = ShapeSummary::FromJson("[0.1,0.2,0.7,0.5]");
  EXPECT_EQ(old.descriptor, (std::vector<double>{ 0.1, 0.2, 0.7, 0.5 }));
  EXPECT_TRUE(old.box.empty());
  EXPECT_TRUE(old.samples.empty());
  const ShapeSummary bad =
    ShapeSummary::FromJson(R"({"moments":[0.1,"x"],"box":[1,2,3],"samples":[1,2,3,4]})");
  ASSERT_EQ(bad.descriptor.size(), 2u);
  EXPECT_TRUE(std::isnan(bad.descriptor[1]));
  EXPECT_TRUE(bad.box.empty());
  EXPECT_TRUE(bad.samples.empty());
  const ShapeSummary hostile =
    ShapeSummary::FromJson(R"({"box":[0,0,0,1,1,"x"],"samples":[0,0,1e999]})");
  EXPECT_TRUE(hostile.box.empty());
  EXPECT_TRUE(hostile.samples.empty());
  EXPECT_TRUE(ShapeSummary::FromJson("not json").descriptor.empty());
  EXPECT_TRUE(ShapeSummary::FromJson("").box.empty());
}
