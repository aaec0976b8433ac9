// SPDX-License-Identifier: GPL-3.0-or-later
// The ranks of an MPI run as seen by a batch job (implemented by the
// command over Open MPI, apps/meshmark/batch_mpi.cpp, when built with it):
// rank 0 schedules and alone writes the registry; every other rank serves
// tasks, one at a time, handed out as it becomes free.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace meshmark
{
class Cluster
{
public:
  virtual ~Cluster() = default;
  virtual int Rank() const = 0;
  virtual int Size() const = 0;
  /// Rank 0 sends text to every other rank; they receive it (collective).
  virtual std::string Broadcast(const std::string& text) = 0;

  // Rank 0.
  virtual void SendTask(int rank, std::size_t task) = 0;
  /// A result that has arrived, if any (does not block).
  virtual bool TryReceiveResult(int& rank, std::string& result) = 0;
  /// Tells every other rank that there is no more work (they leave Serve).
  virtual void StopAll() = 0;

  // The other ranks: runs work(task) for each task received, sending back
  // its result, until StopAll.
  virtual void Serve(const std::function<std::string(std::size_t)>& work) = 0;
};
} // namespace meshmark
