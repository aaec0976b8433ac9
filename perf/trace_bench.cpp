// SPDX-License-Identifier: GPL-3.0-or-later
// Tracing one suspect against a large registry (issue "Catalogue scale",
// deliverable 2: model identification through the shape index, not a
// scan, within 1 s per suspect beyond reading its mark).
//
// The catalogue holds models x 100 licensees: one real model (bunny00,
// marked with surface-private for licensee 7 of 100, its record written)
// and decoys (perf/decoys.h: bunny00 stretched in a random frame, with its
// shape summary and a record holding its registration reference, signed),
// 64 distinct ones shared round the synthetic models, so that a trace ranks
// the candidates by registration as against a real catalogue (with the
// decoys' references cached after the first suspect, as in a trace job).
// Rows are kept in memory, as a trace job keeps them after opening the
// registry (opening is registry_bench's RegistryOpen).
//
//   TraceIndexBuild/N   TraceIndex::Build: the copies grouped, the shapes
//                       indexed (once per trace job)
//   TraceSuspect/N      TraceSuspect on the marked copy in another pose
//   ReadMark            the extraction alone (ReadSoftValues with the
//                       record): what TraceSuspect must not exceed by 1 s
#include "bench_meshes.h"
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "decoys.h"
#include "description/method_description.h"
#include "formats/mesh_formats.h"
#include "pipeline.h"
#include "polydata_access.h"
#include "trace.h"
#include "trace_index.h"
#include "trial_support.h"
#include "vtkXMLPolyDataWriter.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace
{
using namespace meshmark;

const std::string kKey = "trace benchmark key";
constexpr int kLicensees = 100;
constexpr int kGuilty = 7;
const std::string kOptions = R"({"bits":"64","ecc":"false"})";

struct RealCopy
{
  std::string dir, suspect, record, record_sha256;
  ModelRow model;
  TriMesh original; // sanitized
};

// bunny00 marked for licensee kGuilty, written with its record, and the
// suspect: that copy in another pose.
std::unique_ptr<RealCopy> made; // Real()'s, removed at exit

const RealCopy& Real()
{
  auto& r = made;
  if (r)
    return *r;
  r = std::make_unique<RealCopy>();
  char tmpl[] = "/tmp/meshmark-trace-bench-XXXXXX";
  r->dir = ::mkdtemp(tmpl);
  r->record = r->dir + "/copy.record.json";
  const std::string copy = r->dir + "/copy.vtp";
  const Bits cw = LicenseeCodeword(kKey, kGuilty, 64);
  Pipeline p(ShippedPipeline("embed"),
    { { "input", meshmark_bench::MeshPath(1) },
      { "method", "surface-private" },
      { "key", kKey },
      { "options", R"({"bits":"64","ecc":"false","record":")" + r->record + "\"}" },
      { "payload", BitsToHex(cw) },
      { "output", copy } });
  p.Run(false);
  auto* marked = vtkPolyData::SafeDownCast(p.Stage("embed")->GetOutputDataObject(0));
  auto moved = meshmark_bench::Moved(marked);
  r->suspect = r->dir + "/suspect.vtp";
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(r->suspect.c_str());
  w->SetInputData(moved);
  w->Write();
  r->record_sha256 = Sha256Hex(ReadFileBytes(r->record));
  auto* clean = vtkPolyData::SafeDownCast(p.Stage("sanitize")->GetOutputDataObject(0));
  const ShapeSummary s = SummarizeShape(clean);
  TrianglesFromPolyData(clean, r->original);
  r->model = ModelRow{ "real/bunny00.off",
    std::string(64, 'a'),
    1,
    s.vertices,
    s.faces,
    s.diagonal,
    s.area,
    s.DescriptorJson() };
  return *r;
}

// A catalogue of `rows` copies: the real model's 100 and synthetic ones.
const TraceCatalogue& Catalogue(long rows)
{
  static std::map<long, std::unique_ptr<TraceCatalogue>> catalogues;
  auto& c = catalogues[rows];
  if (c)
    return *c;
  const RealCopy& real = Real();
  c = std::make_unique<TraceCatalogue>();
  c->root = real.dir;
  const auto codewords = LicenseeCodewords(kKey, kLicensees, 64);
  for (int l = 0; l < kLicensees; ++l)
    c->licensees.push_back({ "licensee" + std::to_string(l), l });
  KeyedStream ks("seed:trace-bench", "decoys");
  // The decoys: shape text, record file and its sha256.
  constexpr int kDecoys = 64;
  static std::vector<std::tuple<std::string, std::string, std::string>> decoys;
  if (decoys.empty())
  {
    const nlohmann::json record = nlohmann::json::parse(ReadFileBytes(real.record));
    for (int d = 0; d < kDecoys; ++d)
    {
      const DecoyRow row = MakeDecoyRow(StretchedDecoy(real.original, ks), record, kKey);
      const std::string file = "decoy" + std::to_string(d) + ".record.json";
      std::FILE* f = std::fopen((real.dir + "/" + file).c_str(), "wb");
      if (!f || std::fwrite(row.record.data(), 1, row.record.size(), f) != row.record.size())
        throw std::runtime_error("cannot write a decoy record in " + real.dir);
      std::fclose(f);
      decoys.emplace_back(row.shape, file, Sha256Hex(row.record));
    }
  }
  for (long m = 0; m * kLicensees < rows; ++m)
  {
    ModelRow model = real.model;
    const auto& decoy = decoys[static_cast<std::size_t>(m) % decoys.size()];
    if (m > 0)
    {
      char name[64];
      std::snprintf(name, sizeof name, "synthetic/model%07ld.ply", m);
      model.name = name;
      model.shape = std::get<0>(decoy);
    }
    c->models.push_back(model);
    for (int l = 0; l < kLicensees; ++l)
    {
      CopyRow copy;
      copy.model = model.name;
      copy.licensee = c->licensees[static_cast<std::size_t>(l)].name;
      copy.method = "surface-private";
      copy.options = kOptions;
      copy.codeword = BitsToHex(codewords[static_cast<std::size_t>(l)]);
      copy.output = model.name + "/" + copy.licensee + ".ply";
      copy.output_sha256 = std::string(64, 'b');
      copy.record = m == 0 ? real.record : std::get<1>(decoy);
      copy.record_sha256 = m == 0 ? real.record_sha256 : std::get<2>(decoy);
      c->copies.push_back(std::move(copy));
    }
  }
  c->key_fingerprint = KeyFingerprint(kKey);
  c->index = TraceIndex::Build(*c);
  return *c;
}

void TraceIndexBuild(benchmark::State& state)
{
  const TraceCatalogue& c = Catalogue(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(TraceIndex::Build(c)->configs.size());
  state.counters["rows"] = static_cast<double>(state.range(0));
}
BENCHMARK(TraceIndexBuild)->Arg(1000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void TraceSuspectBench(benchmark::State& state)
{
  const TraceCatalogue& c = Catalogue(state.range(0));
  const RealCopy& real = Real();
  for (auto _ : state)
  {
    const TraceResult r = TraceSuspect(real.suspect, c, { kKey }, 1e-6);
    if (!r.licensee || *r.licensee != "licensee" + std::to_string(kGuilty))
    {
      state.SkipWithError("the suspect was not traced to its licensee");
      break;
    }
  }
  state.counters["rows"] = static_cast<double>(state.range(0));
}
BENCHMARK(TraceSuspectBench)
  ->Name("TraceSuspect")
  ->Arg(1000)
  ->Arg(100000)
  ->Arg(1000000)
  ->Unit(benchmark::kMillisecond);

void ReadMark(benchmark::State& state)
{
  const RealCopy& real = Real();
  auto suspect = trials::Load(real.suspect);
  const MethodDescription& m = GetMethod("surface-private");
  for (auto _ : state)
    benchmark::DoNotOptimize(
      ReadSoftValues(m, ExtractionOptions(m, kOptions), kKey, real.record, suspect).size());
}
BENCHMARK(ReadMark)->Unit(benchmark::kMillisecond);
} // namespace

int main(int argc, char** argv)
{
  return meshmark_bench::Main(argc,
    argv,
    []
    {
      if (made)
        std::filesystem::remove_all(made->dir);
    });
}
