// SPDX-License-Identifier: GPL-3.0-or-later
#include "batch_mpi.h"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#ifdef MESHMARK_WITH_MPI
// The C API only (not the deprecated C++ bindings, another library).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace meshmark
{
namespace
{
// The launcher's environment: Open MPI's, or a PMI one.
int LaunchedRanks()
{
  for (const char* v : { "OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE" })
    if (const char* s = std::getenv(v))
      return std::max(1, std::atoi(s));
  return 0;
}

#ifdef MESHMARK_WITH_MPI
constexpr int kTagTask = 1, kTagResult = 2, kTagStop = 3;

class MpiCluster : public Cluster
{
public:
  MpiCluster()
  {
    int ok = 0;
    MPI_Initialized(&ok);
    if (!ok)
      MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &R);
    MPI_Comm_size(MPI_COMM_WORLD, &S);
  }
  ~MpiCluster() override
  {
    if (R == 0)
      StopAll();
    MPI_Finalize();
  }
  int Rank() const override { return R; }
  int Size() const override { return S; }
  std::string Broadcast(const std::string& text) override
  {
    std::uint64_t n = text.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    std::string out = R == 0 ? text : std::string(static_cast<std::size_t>(n), '\0');
    if (n > 0)
      MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
    return out;
  }
  void SendTask(int rank, std::size_t task) override
  {
    std::uint64_t t = task;
    MPI_Send(&t, 1, MPI_UINT64_T, rank, kTagTask, MPI_COMM_WORLD);
  }
  bool TryReceiveResult(int& rank, std::string& result) override
  {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    if (!flag)
      return false;
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    result.assign(static_cast<std::size_t>(n), '\0');
    MPI_Recv(
      result.data(), n, MPI_CHAR, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    rank = st.MPI_SOURCE;
    return true;
  }
  void StopAll() override
  {
    if (Stopped || R != 0)
      return;
    Stopped = true;
    for (int r = 1; r < S; ++r)
      MPI_Send(nullptr, 0, MPI_CHAR, r, kTagStop, MPI_COMM_WORLD);
  }
  void Serve(const std::function<std::string(std::size_t)>& work) override
  {
    for (;;)
    {
      MPI_Status st;
      MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
      if (st.MPI_TAG == kTagStop)
      {
        MPI_Recv(nullptr, 0, MPI_CHAR, 0, kTagStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        return;
      }
      std::uint64_t t = 0;
      MPI_Recv(&t, 1, MPI_UINT64_T, 0, kTagTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      std::string result;
      try
      {
        result = work(static_cast<std::size_t>(t));
      }
      catch (...)
      {
        result.clear(); // rank 0 reports the task as failed
      }
      MPI_Send(
        result.data(), static_cast<int>(result.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
    }
  }

private:
  int R = 0, S = 1;
  bool Stopped = false;
};
#endif
} // namespace

std::unique_ptr<Cluster> StartCluster()
{
  const int ranks = LaunchedRanks();
  if (ranks == 0)
    return nullptr;
#ifdef MESHMARK_WITH_MPI
  return std::make_unique<MpiCluster>();
#else
  if (ranks > 1)
    throw std::runtime_error("run under mpirun with " + std::to_string(ranks) +
                             " ranks, but this meshmark was built without MPI: every rank would "
                             "do the whole job (rebuild with libopenmpi-dev installed)");
  return nullptr;
#endif
}
} // namespace meshmark
