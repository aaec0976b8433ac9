// SPDX-License-Identifier: GPL-3.0-or-later
// What the embed and trace jobs share: progress, workers, reports, the
// registry's opening, rank 0's preparation.
#include "batch_detail.h"

#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/safe_output.h"
#include "formats/text.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <sched.h>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace meshmark::batch_detail
{
namespace
{
std::string Clock(double s)
{
  const long t = static_cast<long>(std::lround(s));
  char b[32];
  std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return b;
}
} // namespace

Progress::Progress(bool on, std::size_t total, const std::string& what)
  : On(on && total > 0)
  , Total(total)
  , What(what)
  , Start(std::chrono::steady_clock::now())
  , Tty(::isatty(2))
{
  Show();
}

void Progress::Step(bool failed)
{
  ++Done;
  Failed += failed ? 1 : 0;
  Show();
}

void Progress::Finish()
{
  if (On && Tty)
    std::cerr << "\n";
}

void Progress::Show()
{
  if (!On)
    return;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
  const std::size_t pct = Done * 100 / Total;
  // Not on a terminal: a line per 10 %, and the last.
  if (!Tty && Done != Total && pct / 10 == LastDecile)
    return;
  LastDecile = pct / 10;
  const int width = 30;
  const int fill = static_cast<int>(Done * width / Total);
  std::string bar(static_cast<std::size_t>(fill), '#');
  bar += std::string(static_cast<std::size_t>(width - fill), '.');
  std::string left =
    Done == 0 ? "?" : Clock(el / static_cast<double>(Done) * static_cast<double>(Total - Done));
  std::cerr << (Tty ? "\r" : "") << "batch: [" << bar << "] " << Done << "/" << Total << " " << What
            << (Failed ? ", " + std::to_string(Failed) + " failed" : "") << ", " << Clock(el)
            << " elapsed, " << left << " left" << (Tty ? "   " : "\n") << std::flush;
}

int WorkerCount(int jobs, std::size_t tasks)
{
  int n = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return static_cast<int>(
    std::min<std::size_t>(static_cast<std::size_t>(n), std::max<std::size_t>(tasks, 1)));
}

// Threads per worker: the cores shared among the workers (the output does
// not depend on it).
void SetWorkerThreads(int workers)
{
  // Once per process: the count does not change, and TBB warns about
  // repeated requests.
  static const bool done = [&]
  {
    // The cores this process may run on (mpirun binds a rank to some).
    cpu_set_t set;
    CPU_ZERO(&set);
    int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (sched_getaffinity(0, sizeof set, &set) == 0)
      cores = std::max(1, CPU_COUNT(&set));
    const int threads = std::max(1, cores / std::max(1, workers));
    if (threads < cores)
      vtkSMPTools::Initialize(threads);
    return true;
  }();
  (void)done;
}

json ErrorResult(const std::string& kind, const std::string& what)
{
  return { { "ok", false }, { "kind", kind }, { "error", what } };
}

void WriteReports(const std::string& base,
  const json& report,
  const std::string& csv,
  const std::string& md)
{
  OutputGroup g;
  WriteFileAtomically(base + ".json", JsonText(report, 2) + "\n");
  WriteFileAtomically(base + ".csv", csv);
  WriteFileAtomically(base + ".md", md);
  g.Commit();
}

// A markdown table cell: a '|' escaped, line breaks as spaces (a suspect's
// file name or an error message may hold either).
std::string Md(const std::string& s)
{
  std::string out;
  for (char c : s)
    out += c == '|'                   ? std::string("\\|")
           : (c == '\n' || c == '\r') ? std::string(" ")
                                      : std::string(1, c);
  return out;
}

std::string Csv(const std::string& s)
{
  if (s.find_first_of(",\"\n\r") == std::string::npos)
    return s;
  std::string q = "\"";
  for (char c : s)
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// The ranks of an MPI run share rank 0's preparation: what prepare()
// returns reaches every rank; a failure reaches them as {"ok": false}.
json ShareSetup(Cluster* cluster, const std::function<json()>& prepare)
{
  json setup;
  try
  {
    setup = prepare();
    setup["ok"] = true;
  }
  catch (...)
  {
    if (cluster)
      cluster->Broadcast(R"({"ok":false})");
    throw;
  }
  if (cluster)
    cluster->Broadcast(JsonText(setup));
  return setup;
}

json LicenseesJson(const std::vector<LicenseeRow>& rows)
{
  json j = json::array();
  for (const auto& l : rows)
    j.push_back({ { "name", l.name }, { "codeword_index", l.codeword_index } });
  return j;
}

std::vector<LicenseeRow> LicenseesFromJson(const json& j)
{
  std::vector<LicenseeRow> rows;
  for (const auto& l : j)
    rows.push_back({ l.at("name").get<std::string>(), l.at("codeword_index").get<std::int64_t>() });
  return rows;
}

// Local workers and, in an MPI run, one per other rank.
int LocalWorkers(const BatchOptions& o, std::size_t tasks)
{
  if (o.cluster && o.cluster->Size() > 1)
    return o.jobs > 0 ? o.jobs : 1;
  return WorkerCount(o.jobs, tasks);
}

// The registry of a job, opened (create: or made) for its key or, for a
// trace, for whichever of its keys made it; then checked against
// --expect-head. Its warnings go to stderr.
std::unique_ptr<Registry> OpenJobRegistry(const Job& job, const BatchOptions& o, bool create)
{
  std::string key = job.key;
  if (!create && job.keys.size() > 1)
  {
    const std::string stored = Registry::StoredKeyFingerprint(job.registry);
    for (const auto& k : job.keys)
      if (MacEqual(KeyFingerprint(k), stored))
        key = k;
  }
  struct stat st;
  if (!o.expect_head.empty() && ::lstat(job.registry.c_str(), &st) != 0)
    throw RegistryError("registry " + job.registry +
                        " does not exist, but --expect-head names a registry with " +
                        std::to_string(RegistryHead::Parse(o.expect_head).seq) + " commits");
  auto r = std::make_unique<Registry>(job.registry, key, create);
  if (!o.expect_head.empty())
    r->CheckDescendsFrom(RegistryHead::Parse(o.expect_head));
  for (const auto& w : r->Warnings())
    std::cerr << "meshmark: warning: registry " << job.registry << ": " << w << "\n";
  return r;
}
} // namespace meshmark::batch_detail
