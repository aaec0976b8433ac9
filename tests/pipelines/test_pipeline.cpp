// SPDX-License-Identifier: GPL-3.0-or-later
// The Pipeline class (pipelines/pipeline.h): stages from JSON, variables,
// connections, and what it refuses (the CLI case run_pipeline drives the
// same through `meshmark run`).
#include "formats/file_policy.h"
#include "pipeline.h"

#include "vtkAlgorithm.h"
#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <string>

namespace
{
using meshmark::Pipeline;
using meshmark::PipelineError;
using nlohmann::json;

std::string Tetrahedron()
{
  return std::string(MESHMARK_SOURCE_DATA_DIR) + "/small/tetrahedron.off";
}

json ReadSanitize(const std::string& file, json sanitizeParams = json::object())
{
  return { { "name", "t" },
    { "stages",
      { { { "id", "r" }, { "type", "read" }, { "params", { { "file", file } } } },
        { { "id", "s" }, { "type", "sanitize" }, { "params", sanitizeParams } } } } };
}

std::string ErrorOf(const json& d, const meshmark::Variables& v = {})
{
  try
  {
    Pipeline p(d, v);
  }
  catch (const PipelineError& e)
  {
    return e.what();
  }
  return "";
}

TEST(Pipeline, BuildsConnectsAndRuns)
{
  Pipeline p(ReadSanitize(Tetrahedron()), {});
  EXPECT_EQ(p.StageIds(), (std::vector<std::string>{ "r", "s" }));
  p.Run(false);
  auto* out = vtkPolyData::SafeDownCast(p.Stage("s")->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->GetNumberOfPoints(), 4);
  EXPECT_EQ(out->GetNumberOfPolys(), 4);
}

TEST(Pipeline, VariablesAndDefaults)
{
  json d = ReadSanitize("${input}", { { "merge_points", "${merge:-false}" } });
  Pipeline p(d, { { "input", Tetrahedron() } });
  p.Run(false);
  EXPECT_NE(ErrorOf(ReadSanitize("${nothing}/x.off")).find("variable 'nothing' is not set"),
    std::string::npos);
  // A stage with "when" exists only when its variable is set.
  d["stages"].push_back({ { "id", "w" },
    { "type", "write" },
    { "when", "out" },
    { "params", { { "file", "${out}" } } } });
  EXPECT_EQ(Pipeline(d, { { "input", Tetrahedron() } }).StageIds().size(), 2u);
}

TEST(Pipeline, RefusesWhatItCannotBuild)
{
  json d = ReadSanitize(Tetrahedron());
  d["stages"][1]["type"] = "no-such-stage";
  EXPECT_NE(ErrorOf(d).find("no-such-stage"), std::string::npos);
  d = ReadSanitize(Tetrahedron(), { { "no_such_parameter", 1 } });
  EXPECT_NE(ErrorOf(d).find("unknown parameter 'no_such_parameter'"), std::string::npos);
  d = ReadSanitize(Tetrahedron());
  d["stages"][1]["input"] = "later";
  EXPECT_NE(ErrorOf(d).find("is not an earlier stage"), std::string::npos);
  // Too many stages.
  json many = { { "stages", json::array() } };
  for (std::size_t i = 0; i <= meshmark::kMaxStages; ++i)
    many["stages"].push_back({ { "type", "sanitize" } });
  EXPECT_NE(ErrorOf(many).find("at most"), std::string::npos);
}

TEST(Pipeline, KeyOnlyInKeyParameters)
{
  const meshmark::Variables v = { { "key", "SeCrEtKeYbYtEs" } };
  for (json d :
    { ReadSanitize("${key}"), ReadSanitize(Tetrahedron(), { { "merge_points", "${key}" } }) })
  {
    const std::string e = ErrorOf(d, v);
    EXPECT_NE(e.find("may be used only in a key parameter"), std::string::npos) << e;
    EXPECT_EQ(e.find("SeCrEtKeYbYtEs"), std::string::npos) << e;
  }
}

TEST(Pipeline, NeverWritesOverWhatItReads)
{
  json d = ReadSanitize(Tetrahedron());
  d["stages"].push_back(
    { { "id", "w" }, { "type", "write" }, { "params", { { "file", Tetrahedron() } } } });
  EXPECT_NE(ErrorOf(d).find("refusing to overwrite"), std::string::npos);
  // Two writers of one file.
  d["stages"][2]["params"]["file"] = "/tmp/mm-pipeline-test.vtp";
  d["stages"].push_back({ { "id", "w2" },
    { "type", "write" },
    { "input", "s" },
    { "params", { { "file", "/tmp/mm-pipeline-test.vtp" } } } });
  EXPECT_NE(ErrorOf(d).find("also writes"), std::string::npos);
  // A device is never an output.
  d["stages"].erase(3);
  d["stages"][2]["params"]["file"] = "/dev/null";
  EXPECT_NE(ErrorOf(d).find("not a regular file"), std::string::npos);
}
} // namespace
