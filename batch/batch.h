// SPDX-License-Identifier: GPL-3.0-or-later
// `meshmark batch JOB.json`: a catalogue marked for many licensees
// ("kind": "embed"), or a folder of suspects traced to their licensees
// ("kind": "trace"), in parallel worker processes, resumable after a
// crash. docs/batch.md documents the job file, the naming rule and the
// order of the file rename and the registry commit.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace meshmark
{
/// A malformed job file (the command's usage error, exit 2).
class JobError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

class Cluster;

struct BatchOptions
{
  int jobs = 0;               // worker processes; 0: one per core (1 on rank 0 of an MPI run)
  bool progress = true;       // a progress bar with the time left on stderr
  Cluster* cluster = nullptr; // an MPI run's ranks (cluster.h), or none
  std::string expect_head;    // --expect-head SEQ:DIGEST: refuse an older registry
};

struct BatchOutcome
{
  nlohmann::json summary; // what --json prints
  std::size_t failed = 0; // tasks that failed (bad files)
};

/// Runs the job file (on every rank of an MPI run: rank 0 schedules,
/// reports and writes the registry; the others serve it and return an
/// empty outcome with "rank" in the summary). Throws JobError (the job
/// file, a file the job must not read or write), InputError (the key
/// file), RegistryError (the registry), OutputError (the output folder;
/// RegistryWriteError when the registry cannot be written: the job stops).
BatchOutcome RunBatchJob(const std::string& job_file, const BatchOptions& options);

/// path relative to the folder dir (both made absolute lexically: "." and
/// ".." resolved, links kept), e.g. "cat/a/cow.off/ann.off" or "../x".
std::string RelativePath(const std::string& path, const std::string& dir);

/// The output tree's naming rule: <out>/<model>/<licensee><ext>, where
/// <model> is the catalogue path relative to the job's folder (extension
/// included, so a/bunny.off and a/bunny.ply differ) and <ext> the output
/// format's.
std::string CopyPath(const std::string& out,
  const std::string& model,
  const std::string& licensee,
  const std::string& ext);
} // namespace meshmark
