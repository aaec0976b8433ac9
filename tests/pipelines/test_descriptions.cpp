// SPDX-License-Identifier: GPL-3.0-or-later
// The method and stage descriptions against the filters they describe:
// every default is what the VTK object holds right after construction,
// every domain is enforced, and the filters resolve and report the
// strength they used.
#include "description/method_description.h"
#include "pipeline.h"
#include "stage_registry.h"
#include "test_support.h"

#include "vtkAlgorithm.h"
#include "vtkAppendPolyData.h"
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNoiseAttack.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSimplifyAttack.h"
#include "vtkUnstructuredGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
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

namespace
{
// The errors an object reports, as messages.
struct ErrorLog
{
  std::vector<std::string> messages;
  vtkNew<vtkCallbackCommand> callback;
  /// Keeps the errors of `a` and of its executive.
  void Watch(vtkAlgorithm* a)
  {
    callback->SetCallback(&ErrorLog::Keep);
    callback->SetClientData(this);
    a->AddObserver(vtkCommand::ErrorEvent, callback);
    a->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, callback);
  }
  static void Keep(vtkObject*, unsigned long, void* self, void* data)
  {
    static_cast<ErrorLog*>(self)->messages.emplace_back(data ? static_cast<const char*>(data) : "");
  }
  std::string All() const
  {
    std::string s;
    for (const std::string& m : messages)
      s += m + "\n";
    return s;
  }
};

// Values just outside a parameter's domain, as its setter takes them (a
// choice by its index, or its text), each with the text an error shows.
std::vector<std::string> OutsideValues(const ParamDescription& p)
{
  std::vector<std::string> v;
  if (p.type == ParamType::Choice)
  {
    if (p.choice_as_text)
      return { "no-such-choice" };
    return { "-1", std::to_string(p.choices.size()) };
  }
  const double step =
    p.type == ParamType::Integer ? 1 : std::max(1e-3, std::abs(p.max - p.min) * 1e-3);
  if (std::isfinite(p.min))
    v.push_back(NumberText(p.min_open ? p.min : p.min - step));
  if (std::isfinite(p.max) && p.max < 1e18)
    v.push_back(NumberText(p.max_open ? p.max : p.max + step));
  return v;
}
} // namespace

// Every property of every stage that has a domain, given a value outside it
// through its setter (as ParaView and C++ do, bypassing the checks of
// pipelines and the command): the run fails before it does anything, with
// an error naming the property and the domain, and leaves the output empty.
// Setters keep the value given (nothing clamps it into the domain).
TEST(StageDescriptions, EveryFilterRefusesValuesOutsideItsDomains)
{
  vtkSmartPointer<vtkPolyData> mesh = meshmark_test::MakeBumpySphere(2);
  const std::string record = testing::TempDir() + "domains.record";
  int checked = 0;
  std::set<std::string> stagesChecked;
  for (const StageDescription& s : StageDescriptions())
  {
    const meshmark::detail::StageEntry& entry = meshmark::detail::FindStageEntry(s.type, "test");
    for (const ParamDescription& p : s.params)
    {
      if (p.type != ParamType::Integer && p.type != ParamType::Number &&
          p.type != ParamType::Choice)
        continue;
      for (const std::string& value : OutsideValues(p))
      {
        // A strength of 0 stands for the default (vtkMeshMarkMethodFilter).
        if (p.property == "Strength" && value == "0")
          continue;
        // The stage as its description makes it (a method's variant), with
        // what it needs to start: a record file, the key.
        std::map<std::string, std::string> start;
        if (s.FindParam("record"))
          start["record"] = record;
        vtkSmartPointer<vtkAlgorithm> a = MakeStage(s.type, start);
        if (s.FindParam("key"))
          entry.bindings.at("key").set(a, *s.FindParam("key"), std::string(32, 'k'));
        ParamDescription raw = p;
        if (p.type == ParamType::Choice && !p.choice_as_text)
          raw.type = ParamType::Integer; // the setter takes the index
        entry.bindings.at(p.name).set(a, raw, value);
        // The setter kept the value (read back as the getter shows it).
        if (entry.bindings.at(p.name).get && p.type != ParamType::Choice)
          EXPECT_EQ(ParseNumber(entry.bindings.at(p.name).get(a, p)), ParseNumber(value))
            << s.type << " " << p.name << " " << value;
        for (int i = 0; i < a->GetNumberOfInputPorts(); ++i)
          a->SetInputDataObject(i, mesh);
        ErrorLog log;
        log.Watch(a);
        a->Update();
        const std::string why = log.All();
        EXPECT_NE(why.find(p.property), std::string::npos)
          << s.type << " " << p.name << " = " << value << ": " << why;
        EXPECT_NE(why.find(p.DomainText()), std::string::npos)
          << s.type << " " << p.name << " = " << value << ": " << why;
        for (int o = 0; o < a->GetNumberOfOutputPorts(); ++o)
        {
          auto* out = vtkPolyData::SafeDownCast(a->GetOutputDataObject(o));
          EXPECT_TRUE(!out || out->GetNumberOfPoints() == 0)
            << s.type << " " << p.name << " = " << value << ": output " << o << " not empty";
        }
        ++checked;
        stagesChecked.insert(s.type);
      }
    }
  }
  std::cout << checked << " values outside their domains refused by " << stagesChecked.size()
            << " stages\n";
  EXPECT_GT(checked, 120);
  EXPECT_GT(stagesChecked.size(), 30u);
}

namespace
{
// Runs `a` on `mesh`: the errors it reported ("" if it succeeded) and
// whether its output has points.
std::pair<std::string, bool> RunOn(vtkAlgorithm* a, vtkPolyData* mesh, double time = -1)
{
  ErrorLog log;
  log.Watch(a);
  a->SetInputDataObject(0, mesh);
  if (time >= 0)
    a->UpdateTimeStep(time);
  else
    a->Update();
  auto* out = vtkPolyData::SafeDownCast(a->GetOutputDataObject(0));
  return { log.All(), out && out->GetNumberOfPoints() > 0 };
}
} // namespace

// The cases a ParaView user met (issue 36): each value is kept as given and
// fails the run with the domain named, after a good run of the same object
// (whose result must not stay shown).
TEST(StageDescriptions, SettersKeepTheValueAndTheRunNamesTheDomain)
{
  vtkSmartPointer<vtkPolyData> mesh = meshmark_test::MakeBumpySphere(2);
  vtkNew<vtkNoiseAttack> noise;
  EXPECT_TRUE(RunOn(noise, mesh).second);
  noise->SetAmplitude(-3);
  EXPECT_EQ(noise->GetAmplitude(), -3);
  auto [why, shown] = RunOn(noise, mesh);
  EXPECT_NE(
    why.find("Amplitude = -3 is out of range (amplitude is in [0, 100])"), std::string::npos)
    << why;
  EXPECT_FALSE(shown);
  noise->SetAmplitude(std::nan(""));
  std::tie(why, shown) = RunOn(noise, mesh);
  EXPECT_NE(why.find("amplitude is in [0, 100]"), std::string::npos) << why;
  EXPECT_FALSE(shown);
  // A level of a time series outside the domain: that step fails, named.
  noise->SetAmplitude(0.1);
  noise->SetLevelSeries("0.1 150");
  std::tie(why, shown) = RunOn(noise, mesh, 150); // the time values are the levels
  EXPECT_NE(why.find("Amplitude = 150 is out of range"), std::string::npos) << why;
  EXPECT_NE(why.find("time step 1 of the level series"), std::string::npos) << why;
  EXPECT_FALSE(shown);
  EXPECT_EQ(noise->GetAmplitude(), 0.1); // the step's level for that run only

  vtkNew<vtkSimplifyAttack> simplify;
  simplify->SetPercent(150);
  EXPECT_EQ(simplify->GetPercent(), 150);
  std::tie(why, shown) = RunOn(simplify, mesh);
  EXPECT_NE(why.find("Percent = 150 is out of range (percent is in [0, 99.9])"), std::string::npos)
    << why;
  EXPECT_FALSE(shown);

  vtkSmartPointer<vtkAlgorithm> embed = MakeStage("cho-mean-embed", {});
  auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(embed);
  e->SetNumberOfBits(0);
  EXPECT_EQ(e->GetNumberOfBits(), 0);
  std::tie(why, shown) = RunOn(embed, mesh);
  EXPECT_NE(why.find("NumberOfBits = 0 is out of range (bits is in [1, 4096])"), std::string::npos)
    << why;
  EXPECT_FALSE(shown);
}

namespace
{
// Every point of an output (empty when it failed).
std::vector<double> OutputPoints(vtkAlgorithm* a)
{
  std::vector<double> v;
  auto* out = vtkPolyData::SafeDownCast(a->GetOutputDataObject(0));
  if (out && out->GetPoints())
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      double p[3];
      out->GetPoint(i, p);
      v.insert(v.end(), p, p + 3);
    }
  return v;
}
} // namespace

// A multiblock of surfaces (as ParaView's glTF reader gives: blocks within
// blocks) is marked as one: every stage given one gives a vtkPolyData, the
// output it gives for the blocks appended into one mesh.
TEST(StageDescriptions, EveryStageTakesAMultiblockOfSurfacesAsOne)
{
  vtkSmartPointer<vtkPolyData> a = meshmark_test::MakeBumpySphere(2);
  vtkNew<vtkPolyData> b;
  b->DeepCopy(a);
  vtkNew<vtkPoints> moved;
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double p[3];
    a->GetPoint(i, p);
    moved->InsertNextPoint(p[0] * 0.5 + 3, p[1] * 0.7, p[2] * 0.6);
  }
  b->SetPoints(moved);
  vtkNew<vtkMultiBlockDataSet> inner, blocks;
  inner->SetBlock(0, b);
  blocks->SetBlock(0, a);
  blocks->SetBlock(1, inner);
  vtkNew<vtkAppendPolyData> append;
  append->AddInputData(a);
  append->AddInputData(b);
  append->Update();
  vtkPolyData* one = append->GetOutput();

  const std::string record = testing::TempDir() + "blocks.record";
  int same = 0;
  for (const StageDescription& s : StageDescriptions())
  {
    if (s.inputs.empty())
      continue;
    const meshmark::detail::StageEntry& entry = meshmark::detail::FindStageEntry(s.type, "test");
    std::vector<double> got[2];
    for (int blocked = 0; blocked < 2; ++blocked)
    {
      std::map<std::string, std::string> start;
      if (s.FindParam("record"))
        start["record"] = record + (blocked ? "-blocks" : "-one");
      vtkSmartPointer<vtkAlgorithm> f = MakeStage(s.type, start);
      if (s.FindParam("key"))
        entry.bindings.at("key").set(f, *s.FindParam("key"), std::string(32, 'k'));
      if (s.FindParam("payload"))
        entry.bindings.at("payload").set(f, *s.FindParam("payload"), "0123456789abcdef");
      for (std::size_t i = 0; i < s.inputs.size(); ++i)
        if (s.inputs[i].blocks)
          f->SetInputDataObject(
            static_cast<int>(i), blocked ? static_cast<vtkDataObject*>(blocks.Get()) : one);
      ErrorLog log;
      log.Watch(f);
      f->Update();
      if (s.outputs.empty())
        continue;
      EXPECT_TRUE(vtkPolyData::SafeDownCast(f->GetOutputDataObject(0)))
        << s.type << ": " << f->GetOutputDataObject(0)->GetClassName();
      got[blocked] = OutputPoints(f);
    }
    EXPECT_EQ(got[0], got[1]) << s.type;
    if (!got[0].empty() && got[0] == got[1])
      ++same;
  }
  // Stages that cannot run on a plain sphere (strips without distances,
  // extractions without a record) fail alike on both.
  std::cout << same << " stages give the same output for the blocks and for them appended\n";
  EXPECT_GT(same, 20);
}

// A multiblock that holds no surface, or a block that is not one, is
// refused with a message (the block's index and type), the output empty.
TEST(StageDescriptions, AMultiblockWithoutSurfacesIsRefused)
{
  vtkNew<vtkMultiBlockDataSet> none;
  vtkNew<vtkMultiBlockDataSet> mixed;
  mixed->SetBlock(0, meshmark_test::MakeBumpySphere(1));
  vtkNew<vtkUnstructuredGrid> grid;
  mixed->SetBlock(1, grid);
  for (const std::string type : { "sanitize", "noise", "cho-mean-embed" })
  {
    for (vtkMultiBlockDataSet* input : { none.Get(), mixed.Get() })
    {
      vtkSmartPointer<vtkAlgorithm> f = MakeStage(type, {});
      ErrorLog log;
      log.Watch(f);
      f->SetInputDataObject(0, input);
      f->Update();
      const std::string why = log.All();
      EXPECT_NE(why.find(input == none.Get() ? "hold no surface"
                                             : "block 2 of the input is a vtkUnstructuredGrid"),
        std::string::npos)
        << type << ": " << why;
      auto* out = vtkPolyData::SafeDownCast(f->GetOutputDataObject(0));
      EXPECT_TRUE(out && out->GetNumberOfPoints() == 0) << type;
    }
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
