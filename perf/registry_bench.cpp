// SPDX-License-Identifier: GPL-3.0-or-later
// The registry's part of each copy a batch issues, and opening a large
// registry (issue "The registry is evidence": flat within 1.5x from 10^3 to
// 10^6 rows, at most 5 ms a copy at 10^6; opening and verifying 10^6 rows
// at most 10 s).
//
// RegistryCommit/N: Registry::RecordCopy, the call the batch's parent makes
// for every copy (batch.cpp, after the copy's rename), on a registry that
// already holds N copies. The earlier rows are synthetic (models x 100
// licensees, fields of a real copy's sizes), written under the key by this
// helper in large transactions. RegistryOpen/N: the constructor (schema,
// every row's MAC, the multiset sum, the last head).
//
// The registries are made once in MESHMARK_BENCH_DIR (default /tmp) and
// kept: registry-bench-N.sqlite (10^6 rows: about 0.6 GB).
#include "registry.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace
{
using namespace meshmark;

const std::string kKey = "registry benchmark key";
constexpr int kLicensees = 100;

std::string Dir()
{
  const char* d = std::getenv("MESHMARK_BENCH_DIR");
  return d && *d ? d : "/tmp";
}

std::string Name(const char* prefix, long i, int width)
{
  char b[64];
  std::snprintf(b, sizeof b, "%s%0*ld", prefix, width, i);
  return b;
}

ModelRow Model(long m)
{
  ModelRow r;
  r.name = "catalogue/" + Name("model", m, 6) + ".ply";
  r.sha256 = std::string(64, 'a');
  r.bytes = 1234567;
  r.vertices = 34834;
  r.faces = 69451;
  r.diagonal = 0.2678;
  r.area = 0.05716;
  r.shape = "[0.1094,0.3398,0.5508,0.7968]";
  return r;
}

CopyRow Copy(const ModelRow& m, const std::string& licensee)
{
  CopyRow c;
  c.model = m.name;
  c.licensee = licensee;
  c.method = "surface-private";
  c.options = R"({"bits":"64","ecc":"false"})";
  c.strength = 0.05;
  c.codeword = "0123456789abcdef";
  c.output = m.name + "/" + licensee + ".ply";
  c.output_sha256 = std::string(64, 'b');
  c.record = m.name + "/" + licensee + ".record.json";
  c.record_sha256 = std::string(64, 'c');
  c.created = "2026-12-22T00:00:00Z";
  return c;
}

// The registry with `copies` copies, made if missing.
std::string Registry(long copies)
{
  const std::string path = Dir() + "/registry-bench-" + std::to_string(copies) + ".sqlite";
  struct stat st;
  if (::stat(path.c_str(), &st) == 0)
    return path;
  const std::string tmp = path + ".making";
  ::unlink(tmp.c_str());
  {
    meshmark::Registry r(tmp, kKey, true);
    std::vector<std::string> names;
    for (int l = 0; l < kLicensees; ++l)
      names.push_back(Name("licensee", l, 3));
    r.AddLicensees(names);
    for (long m = 0; m * kLicensees < copies; ++m)
    {
      const ModelRow model = Model(m);
      std::vector<CopyRow> rows;
      for (int l = 0; l < kLicensees && m * kLicensees + l < copies; ++l)
        rows.push_back(Copy(model, names[static_cast<std::size_t>(l)]));
      r.RecordCopies(model, rows);
    }
  }
  std::rename(tmp.c_str(), path.c_str());
  return path;
}

void RegistryCommit(benchmark::State& state)
{
  // A working copy, so that every run starts from N rows.
  const std::string work = Dir() + "/registry-bench-work.sqlite";
  std::filesystem::copy_file(
    Registry(state.range(0)), work, std::filesystem::copy_options::overwrite_existing);
  meshmark::Registry r(work, kKey, true);
  long next = 0;
  const ModelRow model = Model(9999999);
  for (auto _ : state)
  {
    // A copy of a new model for a new licensee name each time: an insert,
    // as the batch makes for every copy.
    r.RecordCopy(model, Copy(model, Name("bench", next++, 9)));
  }
  state.counters["rows"] = static_cast<double>(state.range(0));
  state.SetLabel("per copy");
}
BENCHMARK(RegistryCommit)
  ->Arg(1000)
  ->Arg(100000)
  ->Arg(1000000)
  ->Unit(benchmark::kMillisecond)
  ->MinTime(3.0);

void RegistryOpen(benchmark::State& state)
{
  const std::string path = Registry(state.range(0));
  for (auto _ : state)
  {
    meshmark::Registry r(path, kKey, false);
    benchmark::DoNotOptimize(r.Head().seq);
  }
  state.counters["rows"] = static_cast<double>(state.range(0));
}
BENCHMARK(RegistryOpen)
  ->Arg(1000)
  ->Arg(100000)
  ->Arg(1000000)
  ->Unit(benchmark::kMillisecond)
  ->Iterations(3);
} // namespace

BENCHMARK_MAIN();
