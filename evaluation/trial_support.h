// SPDX-License-Identifier: GPL-3.0-or-later
// What the trial runners (null trials, trace trials) share: meshes loaded
// and copied for a thread, one stage run on one mesh, marks and attacks by
// name, keys drawn from a stream, binomial intervals, the KS
// distribution, plots. Not installed.
#pragma once

#include "crypto/keyed_prf.h"
#include "description/method_description.h"
#include "mesh/mesh_cleaning.h"
#include "vtkSmartPointer.h"

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

class vtkAlgorithm;
class vtkDataObject;
class vtkPolyData;

namespace meshmark
{
namespace trials
{
/// A deep copy (VTK's pipeline writes into its inputs: one per thread).
vtkSmartPointer<vtkPolyData> Copy(vtkDataObject* d);
/// The split seams `after` opened in `before` (same vertices): vertices at
/// the position of an earlier one put elsewhere than it; the widest gap in %
/// of the bounding-box diagonal of `before`. Empty for meshes of different
/// sizes.
SeamGaps OpenedSeams(vtkPolyData* before, vtkPolyData* after);
/// What a warning about opened seams says, without the fix (each front end
/// names its own): "the mark moved N vertices apart ... diagonal".
std::string OpenedSeamsText(std::size_t opened, double widest_percent);
/// 32 random key bytes.
std::string RandomKey(KeyedStream& ks);
/// Runs one stage on one input; throws std::runtime_error with its first error.
vtkSmartPointer<vtkPolyData> RunStage(vtkAlgorithm* a, vtkPolyData* in);
/// A mesh file read and sanitized (the shipped "info" pipeline).
vtkSmartPointer<vtkPolyData> Load(const std::string& path);
/// A fresh temporary file name for a record (the caller removes it).
std::string TempRecordPath();
/// The method's embedding of payload (hex) under key at its default strength.
vtkSmartPointer<vtkPolyData> Embed(const MethodDescription& m,
  vtkPolyData* mesh,
  const std::string& key,
  const std::string& payload,
  std::size_t bits,
  const std::string& record);
/// A protocol attack by name and level (attack_protocol.h), seeded.
vtkSmartPointer<vtkPolyData> Attack(const std::string& name,
  const std::string& level,
  std::uint64_t seed,
  vtkPolyData* mesh);
/// P[Binomial(n, a) <= c].
double BinomialCdf(std::size_t n, double a, std::size_t c);
/// The central 95 % interval of Binomial(n, a) counts.
std::pair<std::size_t, std::size_t> BinomialInterval(std::size_t n, double a);
/// Kolmogorov's limiting distribution: P[sqrt(n) D > x].
double KolmogorovQ(double x);
/// The given names, or (none given) every file in dir, sorted. Throws
/// EvaluationError (Input) when dir cannot be listed.
std::vector<std::string> MeshNames(const std::string& dir, const std::vector<std::string>& given);

/// Runs trials 0..n-1 on `jobs` threads. make_worker() is called once per
/// thread and returns that thread's trial function (holding its own copies
/// of the meshes: VTK's pipeline writes into its inputs). Unless quiet,
/// prints "<what>: k/n trials, S s" every `every` trials and at the end.
void RunTrials(std::size_t n,
  int jobs,
  const std::function<std::function<void(std::size_t)>()>& make_worker,
  const std::string& what,
  std::size_t every,
  bool quiet);

/// "%.6g".
std::string Num(double v);
/// Runs a gnuplot script (no picture when gnuplot is missing).
void Plot(const std::string& script);
} // namespace trials
} // namespace meshmark
