// SPDX-License-Identifier: GPL-3.0-or-later
// RunBatchJob: a job file run on this machine's workers and, under
// mpirun, served by the other ranks (the jobs: embed_job.cpp, trace_job.cpp).
#include "batch.h"

#include "batch_detail.h"
#include "formats/file_policy.h"
#include "formats/text.h"

#include <cstdlib>
#include <memory>
#include <string>

namespace meshmark
{
namespace
{
using namespace batch_detail;

// A rank other than 0: rank 0's setup, then tasks until it says stop.
BatchOutcome ServeRank(const std::string& job_file, const BatchOptions& o)
{
  BatchOutcome out;
  out.summary = { { "rank", o.cluster->Rank() } };
  const json setup = ParseJsonBounded(o.cluster->Broadcast(""));
  if (!setup.is_object() || !setup.value("ok", false))
    return out; // rank 0 failed before any work, and says why
  std::unique_ptr<Job> job;
  std::string why;
  try
  {
    job = std::make_unique<Job>(ParseJob(job_file));
  }
  catch (const std::exception& e)
  {
    why = "rank " + std::to_string(o.cluster->Rank()) + " cannot read the job: " + e.what();
  }
  const char* local = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  const int perMachine = local ? std::max(1, std::atoi(local)) : 1;
  // The job's files on this rank too: its outputs confined to the output
  // tree rank 0 made (a shared file system).
  RunFiles files;
  if (job)
  {
    try
    {
      DeclareInputFile(job->file, "the job file");
      for (const auto& k : job->key_files)
        DeclareKeyFile(k);
      DeclareInputFile(job->registry, "the registry");
      files.ConfineOutputsTo(job->out);
    }
    catch (const std::exception& e)
    {
      why = "rank " + std::to_string(o.cluster->Rank()) + ": " + e.what() +
            " (the output tree must be on a file system every rank shares)";
      job.reset();
    }
  }
  if (!job)
  {
    o.cluster->Serve([&](std::size_t) { return JsonText(ErrorResult("input", why)); });
    return out;
  }
  if (job->kind == "embed")
  {
    const std::vector<LicenseeRow> licensees = LicenseesFromJson(setup.at("licensees"));
    auto worker = MakeEmbedWorker(*job, licensees);
    o.cluster->Serve(
      [&](std::size_t t)
      {
        SetWorkerThreads(perMachine);
        return RunEmbedTask(*worker, t);
      });
  }
  else
  {
    const TraceCatalogue catalogue = CatalogueFromJson(setup.at("catalogue"));
    o.cluster->Serve(
      [&](std::size_t t)
      {
        SetWorkerThreads(perMachine);
        return TraceOne(*job, catalogue, t);
      });
  }
  return out;
}
} // namespace

BatchOutcome RunBatchJob(const std::string& job_file, const BatchOptions& options)
{
  if (options.cluster && options.cluster->Rank() != 0)
    return ServeRank(job_file, options);
  // Rank 0's errors before the setup is shared still release the others.
  std::unique_ptr<Job> job;
  try
  {
    job = std::make_unique<Job>(ParseJob(job_file));
  }
  catch (...)
  {
    if (options.cluster)
      options.cluster->Broadcast(R"({"ok":false})");
    throw;
  }
  return job->kind == "embed" ? RunEmbedJob(*job, options) : RunTraceJob(*job, options);
}
} // namespace meshmark
