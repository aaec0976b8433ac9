// SPDX-License-Identifier: GPL-3.0-or-later
#include "trial_support.h"

#include "formats/text.h"
#include "geometry/mesh_geometry.h"

#include "attack_protocol.h"
#include "evaluation_error.h"
#include "pipeline.h"

#include "vtkAlgorithm.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkNew.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>
#include <vector>

namespace meshmark
{
namespace trials
{
vtkSmartPointer<vtkPolyData> Copy(vtkDataObject* d)
{
  auto p = vtkSmartPointer<vtkPolyData>::New();
  p->DeepCopy(vtkPolyData::SafeDownCast(d));
  return p;
}

SeamGaps OpenedSeams(vtkPolyData* before, vtkPolyData* after)
{
  SeamGaps g;
  if (!before || !after || before->GetNumberOfPoints() != after->GetNumberOfPoints())
    return g;
  const auto n = static_cast<std::size_t>(before->GetNumberOfPoints());
  std::vector<double> a(3 * n), b(3 * n);
  for (std::size_t i = 0; i < n; ++i)
  {
    before->GetPoint(static_cast<vtkIdType>(i), &a[3 * i]);
    after->GetPoint(static_cast<vtkIdType>(i), &b[3 * i]);
  }
  g = MeasureSeamGaps(a.data(), b.data(), n);
  const double diag = BoundingBoxDiagonal(a.data(), n);
  g.widest = diag > 0 ? 100.0 * g.widest / diag : 0.0;
  return g;
}

std::string OpenedSeamsText(std::size_t opened, double widest_percent)
{
  std::ostringstream s;
  s << "the mark moved " << opened
    << " vertices apart from a vertex at the same position (split seams, such as texture "
       "seams), opening gaps of up to "
    << widest_percent << " % of the bounding-box diagonal";
  return s.str();
}

std::string RandomKey(KeyedStream& ks)
{
  std::string key(32, '\0');
  for (auto& ch : key)
    ch = static_cast<char>(ks.NextBelow(256));
  return key;
}

// Runs one stage on one input; throws with the stage's first error.
vtkSmartPointer<vtkPolyData> RunStage(vtkAlgorithm* a, vtkPolyData* in)
{
  vtkNew<vtkMeshMarkErrorObserver> errors;
  errors->Watch(a);
  a->SetInputDataObject(in);
  a->Update();
  if (errors->HasError())
    throw std::runtime_error(errors->GetErrors().front());
  return Copy(a->GetOutputDataObject(0));
}

vtkSmartPointer<vtkPolyData> Load(const std::string& path)
{
  Pipeline p(ShippedPipeline("info"), { { "input", path } });
  p.Run(false);
  return Copy(p.Stage("sanitize")->GetOutputDataObject(0));
}

std::string TempRecordPath()
{
  char tmpl[] = "/tmp/meshmark-record-XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd < 0)
    throw EvaluationError(EvaluationError::Failure, "cannot create a temporary record file");
  close(fd);
  return tmpl;
}

vtkSmartPointer<vtkPolyData> Embed(const MethodDescription& m,
  vtkPolyData* mesh,
  const std::string& key,
  const std::string& payload,
  std::size_t bits,
  const std::string& record)
{
  std::map<std::string, std::string> p = {
    { "key", key }, { "payload", payload }, { "bits", std::to_string(bits) }
  };
  if (!record.empty())
    p["record"] = record;
  auto e = MakeStage(m.EmbedStage(), p);
  return RunStage(e, mesh);
}

vtkSmartPointer<vtkPolyData> Attack(const std::string& name,
  const std::string& level,
  std::uint64_t seed,
  vtkPolyData* mesh)
{
  const AttackSpec* a = FindAttack(name);
  auto s = MakeStage(a->stage, AttackParams(*a, level, seed));
  return RunStage(s, mesh);
}

// P[Binomial(n, a) <= c] by summing the terms in log space.
double BinomialCdf(std::size_t n, double a, std::size_t c)
{
  double s = 0;
  for (std::size_t k = 0; k <= c && k <= n; ++k)
  {
    const double lt = std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                      static_cast<double>(k) * std::log(a) +
                      static_cast<double>(n - k) * std::log1p(-a);
    s += std::exp(lt);
  }
  return std::min(1.0, s);
}

// The central 95 % interval of Binomial(n, a) counts.
std::pair<std::size_t, std::size_t> BinomialInterval(std::size_t n, double a)
{
  std::size_t lo = 0, hi = 0;
  while (lo < n && BinomialCdf(n, a, lo) < 0.025)
    ++lo;
  hi = lo;
  while (hi < n && BinomialCdf(n, a, hi) < 0.975)
    ++hi;
  return { lo, hi };
}

// Kolmogorov's limiting distribution: P[sqrt(n) D > x].
double KolmogorovQ(double x)
{
  if (x < 0.2)
    return 1;
  double s = 0;
  for (int k = 1; k <= 100; ++k)
    s += (k % 2 ? 2.0 : -2.0) * std::exp(-2.0 * k * k * x * x);
  return std::clamp(s, 0.0, 1.0);
}

std::string Num(double v)
{
  return NumberWithDigits(v, 6);
}

void Plot(const std::string& script)
{
  FILE* g = popen("gnuplot 2>/dev/null", "w");
  if (!g)
    return;
  std::fputs(script.c_str(), g);
  pclose(g);
}
std::vector<std::string> MeshNames(const std::string& dir, const std::vector<std::string>& given)
{
  if (!given.empty())
    return given;
  std::vector<std::string> names;
  DIR* d = opendir(dir.c_str());
  if (!d)
    throw EvaluationError(EvaluationError::Input, dir + ": cannot list meshes");
  while (dirent* e = readdir(d))
    if (e->d_name[0] != '.')
      names.push_back(e->d_name);
  closedir(d);
  std::sort(names.begin(), names.end());
  return names;
}

void RunTrials(std::size_t n,
  int jobs,
  const std::function<std::function<void(std::size_t)>()>& make_worker,
  const std::string& what,
  std::size_t every,
  bool quiet)
{
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{ 0 }, done{ 0 };
  std::mutex outMutex;
  auto loop = [&]()
  {
    const std::function<void(std::size_t)> trial = make_worker();
    for (std::size_t t; (t = next++) < n;)
    {
      trial(t);
      const std::size_t k = ++done;
      if (!quiet && (k % every == 0 || k == n))
      {
        std::lock_guard<std::mutex> lock(outMutex);
        const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cerr << what << ": " << k << "/" << n << " trials, " << Num(secs) << " s\n";
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, jobs); ++j)
    threads.emplace_back(loop);
  for (auto& th : threads)
    th.join();
}

} // namespace trials
} // namespace meshmark
