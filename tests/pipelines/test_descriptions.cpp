// SPDX-License-Identifier: GPL-3.0-or-later
// The method and stage descriptions against the filters they describe:
// every default is what the VTK object holds right after construction,
// every domain is enforced, and the filters resolve and report the
// strength they used.
#include "description/method_description.h"
#include "pipeline.h"
#include "test_support.h"

#include "vtkAlgorithm.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace meshmark;

TEST(StageDescriptions, EveryDefaultIsTheObjectsValueAfterConstruction)
{
  int compared = 0;
  for (const StageDescription& s : StageDescriptions())
  {
    vtkSmartPointer<vtkAlgorithm> a = MakeStage(s.type, {});
    ASSERT_NE(a, nullptr) << s.type;
    EXPECT_EQ(a->GetClassName(), s.vtk_class) << s.type;
    EXPECT_EQ(a->GetNumberOfInputPorts(), static_cast<int>(s.inputs.size())) << s.type;
    EXPECT_EQ(a->GetNumberOfOutputPorts(), static_cast<int>(s.outputs.size())) << s.type;
    for (const ParamDescription& p : s.params)
    {
      EXPECT_FALSE(p.help.empty()) << s.type << " " << p.name;
      EXPECT_FALSE(p.property.empty()) << s.type << " " << p.name;
      if (p.type == ParamType::Secret)
        continue;
      const std::string got = StageParameterValue(a, s.type, p.name);
      if (p.default_value.empty())
        EXPECT_EQ(got, "") << s.type << " " << p.name;
      else
      {
        EXPECT_EQ(got, p.Check(p.default_value)) << s.type << " " << p.name;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 80);
}

TEST(StageDescriptions, ValuesOutsideTheirDomainAreRefused)
{
  // Each of these was silently clamped or passed through before.
  const std::vector<std::pair<std::string, std::map<std::string, std::string>>> bad = {
    { "geodesic-mean-embed", { { "strength", "0.6" } } },
    { "geodesic-var-embed", { { "strength", "0.99" } } },
    { "cho-var-embed", { { "strength", "0" } } },
    { "cho-mean-embed", { { "strength", "nan" } } },
    { "cho-mean-embed", { { "strength", "-0.1" } } },
    { "normal-bins-embed", { { "bins", "20000" } } },
    { "normal-bins-embed", { { "optimiser", "newton" } } },
    { "normal-bins-extract", { { "max_residual", "150" } } },
    { "noise", { { "amplitude", "-1" } } },
    { "quantize", { { "bits", "31" } } },
    { "crop", { { "seed", "-3" } } },
    { "simplify", { { "method", "clustering" } } },
    { "cho-mean-embed", { { "bits", "1.5" } } },
  };
  for (const auto& [type, params] : bad)
    EXPECT_THROW(MakeStage(type, params), PipelineError) << type << " " << params.begin()->first;
  // The message names the parameter and its domain.
  try
  {
    MakeStage("geodesic-mean-embed", { { "strength", "0.6" } });
  }
  catch (const PipelineError& e)
  {
    EXPECT_NE(std::string(e.what()).find("(0, 0.49]"), std::string::npos) << e.what();
  }
}

TEST(StageDescriptions, NumbersReachTheFiltersAtFullPrecision)
{
  auto a = MakeStage("cho-mean-embed", { { "strength", "4e-7" } });
  EXPECT_EQ(vtkMeshMarkEmbedFilter::SafeDownCast(a)->GetStrength(), 4e-7);
  a = MakeStage("cho-mean-embed", { { "strength", "0.0123456789012345" } });
  EXPECT_EQ(vtkMeshMarkEmbedFilter::SafeDownCast(a)->GetStrength(), 0.0123456789012345);
}

TEST(MethodDescriptions, EveryMethodHasItsStagesAndSaneStrengths)
{
  std::set<std::string> names;
  for (const MethodDescription& m : Methods())
  {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_GT(m.default_strength, 0) << m.name;
    EXPECT_LE(m.default_strength, m.calibration_ceiling) << m.name;
    EXPECT_LE(m.calibration_ceiling, m.max_strength) << m.name;
    const StageDescription& e = GetStageDescription(m.EmbedStage());
    const StageDescription& x = GetStageDescription(m.ExtractStage());
    EXPECT_EQ(e.vtk_class, m.embed_class);
    EXPECT_EQ(x.vtk_class, m.extract_class);
    EXPECT_EQ(e.method, m.name);
    // A parameter both stages take must be given to both: it is in both.
    for (const MethodParam& p : m.params)
      if (p.use == ParamUse::Both)
      {
        EXPECT_NE(e.FindParam(p.param.name), nullptr) << m.name << " " << p.param.name;
        EXPECT_NE(x.FindParam(p.param.name), nullptr) << m.name << " " << p.param.name;
      }
  }
  // Every method named once, and the shipped ones (the papers' five,
  // geodesic-robust, geodesic-private, surface-private) among them: a new
  // method folder adds to the list without an edit here.
  EXPECT_EQ(names.size(), Methods().size());
  for (const char* shipped : { "cho-mean",
         "cho-var",
         "geodesic-mean",
         "geodesic-var",
         "geodesic-robust",
         "geodesic-private",
         "normal-bins",
         "surface-private" })
    EXPECT_EQ(names.count(shipped), 1u) << shipped;
  EXPECT_THROW(GetMethod("benedens"), std::invalid_argument);
}

// The filter resolves its default strength and reports the one it used, in
// the diagnostics too (they recorded 0, and cho-var used 0.02).
TEST(MethodDescriptions, FiltersUseAndReportTheDescribedDefaultStrength)
{
  vtkSmartPointer<vtkPolyData> mesh = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  for (const char* method : { "cho-mean", "cho-var", "geodesic-mean", "geodesic-var" })
  {
    const MethodDescription& m = GetMethod(method);
    auto a = MakeStage(m.EmbedStage(),
      { { "key", "k" }, { "payload", "0123456789abcdef" }, { "diagnostics", "true" } });
    auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(a);
    EXPECT_EQ(e->GetStrength(), m.default_strength) << method;
    e->SetInputData(mesh);
    e->Update();
    EXPECT_EQ(e->GetStrengthUsed(), m.default_strength) << method;
    auto* diag = vtkPolyData::SafeDownCast(e->GetOutputDataObject(1));
    auto* s = vtkDoubleArray::SafeDownCast(diag->GetFieldData()->GetArray("WatermarkStrength"));
    ASSERT_NE(s, nullptr) << method;
    EXPECT_EQ(s->GetValue(0), m.default_strength) << method;
    // The extraction's soft values are on the +-1 scale at its default.
    auto xa =
      MakeStage(m.ExtractStage(), { { "key", "k" }, { "expected_payload", "0123456789abcdef" } });
    auto* x = vtkMeshMarkExtractFilter::SafeDownCast(xa);
    x->SetInputConnection(e->GetOutputPort(0));
    x->Update();
    EXPECT_EQ(x->GetStrengthUsed(), m.default_strength) << method;
    EXPECT_TRUE(x->GetCompared());
    EXPECT_LE(x->GetBitErrorRate(), 0.05) << method;
  }
}

TEST(MethodDescriptions, StrengthOutOfRangeFailsTheRun)
{
  vtkSmartPointer<vtkPolyData> mesh = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  auto a = MakeStage("cho-mean-embed", { { "key", "k" }, { "payload", "0123456789abcdef" } });
  auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(a);
  e->SetStrength(0.7); // as the plugin could, bypassing the pipeline's check
  e->SetInputData(mesh);
  e->Update();
  auto* out = vtkPolyData::SafeDownCast(e->GetOutputDataObject(0));
  EXPECT_EQ(out->GetNumberOfPoints(), 0);
}
