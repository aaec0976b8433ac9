// SPDX-License-Identifier: GPL-3.0-or-later
// The batch library's internals (not installed): a job file read and
// checked (Job, ParseJob: docs/batch.md), the paths of a job's files, the
// workers' shared pieces (progress, reports, the registry's opening), and
// the embed and trace jobs run by RunBatchJob (batch.h).
#pragma once

#include "batch.h"
#include "cluster.h"
#include "registry.h"
#include "trace.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace meshmark::batch_detail
{
using nlohmann::json;

// ------------------------------------------------------------- paths

/// The folder of a path ("." for a bare name).
std::string Dirname(const std::string& p);
/// rel under dir (rel itself when absolute).
std::string Join(const std::string& dir, const std::string& rel);
/// An absolute path without "." and ".." (lexically; links are kept).
std::string Absolute(const std::string& p);
/// Creates dir and the folders above it that are missing. With a root (an
/// existing folder above dir), every folder from the root down must stay
/// within the root's real path (FilePolicyError otherwise).
void MakeDirs(const std::string& dir, const std::string& root = "");
bool IsFolder(const std::string& p);
std::string Lower(std::string s);
/// The mesh extension of a catalogue file (".off" for "x.off.gz"), or "".
std::string MeshExtension(const std::string& name);
/// s as JSON text (for messages).
std::string Quoted(const std::string& s);

// ------------------------------------------------------------- the job

struct Job
{
  std::string file, dir; // the job file and its folder
  std::string kind;
  std::vector<std::string> patterns;
  std::string out, registry, key_file;
  std::vector<std::string> key_files; // a trace job's: every key it may need (key_file first)
  std::vector<std::string> licensees;
  std::string method;
  json options = json::object(); // checked, canonical (values as text)
  double target_mrms = 0;
  std::string format = "same";
  double false_accusation = kDefaultFalseAccusation;
  std::size_t candidates = kTraceCandidates; // a trace job's: models read per private configuration
  std::string key;
  std::vector<std::string> keys; // of key_files

  // The catalogue (or the suspects): names relative to dir, sorted.
  std::vector<std::string> inputs;
  /// Files a glob of "inputs" matched that are not meshes (an OBJ's .mtl,
  /// textures): not models, left out and reported.
  std::vector<std::string> not_models;
};

/// Reads and checks a job file. Throws JobError (exit 2), InputError (a
/// key file: exit 3).
Job ParseJob(const std::string& file);
/// The extension of a model's copies.
std::string CopyExtension(const Job& job, const std::string& input);
/// The payload bits of an embed job (after error correction).
std::size_t PayloadBits(const Job& job);

// ------------------------------------------------------------- workers

class Progress
{
public:
  Progress(bool on, std::size_t total, const std::string& what);
  void Step(bool failed);
  void Finish();

private:
  void Show();
  bool On;
  std::size_t Total, Done = 0, Failed = 0;
  std::size_t LastDecile = 100;
  std::string What;
  std::chrono::steady_clock::time_point Start;
  bool Tty;
};

/// Workers for `tasks` tasks: `jobs` (0: one per core), at most one a task.
int WorkerCount(int jobs, std::size_t tasks);
/// Local workers and, in an MPI run, one per other rank.
int LocalWorkers(const BatchOptions& o, std::size_t tasks);
/// Threads per worker: the cores shared among the workers.
void SetWorkerThreads(int workers);
/// A task's failure as a worker reports it.
json ErrorResult(const std::string& kind, const std::string& what);
/// The reports base.json, base.csv and base.md, written together.
void WriteReports(const std::string& base,
  const json& report,
  const std::string& csv,
  const std::string& md);
/// A markdown table cell; a CSV field.
std::string Md(const std::string& s);
std::string Csv(const std::string& s);
/// Rank 0's preparation, shared with the other ranks of an MPI run.
json ShareSetup(Cluster* cluster, const std::function<json()>& prepare);
json LicenseesJson(const std::vector<LicenseeRow>& rows);
std::vector<LicenseeRow> LicenseesFromJson(const json& j);
/// The job's registry, opened (create: or made) for its key or, for a
/// trace, whichever of its keys made it, checked against --expect-head.
std::unique_ptr<Registry> OpenJobRegistry(const Job& job, const BatchOptions& o, bool create);

// ------------------------------------------------------------- the jobs

/// What a worker of an embed job keeps between tasks (embed_job.cpp).
struct EmbedWorker;
struct EmbedWorkerDeleter
{
  void operator()(EmbedWorker* w) const;
};
using EmbedWorkerPtr = std::unique_ptr<EmbedWorker, EmbedWorkerDeleter>;

/// An embed job's task t, run in a worker: the result line.
std::string RunEmbedTask(EmbedWorker& worker, std::size_t t);
EmbedWorkerPtr MakeEmbedWorker(const Job& job, const std::vector<LicenseeRow>& licensees);
BatchOutcome RunEmbedJob(const Job& job, const BatchOptions& o);

/// A trace job's suspect t, run in a worker: the result line.
std::string TraceOne(const Job& job, const TraceCatalogue& catalogue, std::size_t t);
json CatalogueJson(const TraceCatalogue& c);
TraceCatalogue CatalogueFromJson(const json& j);
BatchOutcome RunTraceJob(const Job& job, const BatchOptions& o);
} // namespace meshmark::batch_detail
