// SPDX-License-Identifier: GPL-3.0-or-later
// A pool of worker processes for batch work: tasks are handed out one at a
// time as workers become free (so that one large model does not stall the
// others), each runs in a forked child (a crash or a leak in one file
// stays there), and the results come back to the parent, which alone
// touches the registry.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace meshmark
{
class Cluster;

/// Runs work(i) for every task i in `tasks` in `jobs` forked workers.
/// work runs in a child and returns one line of text (no newline), its
/// result; done(i, result) runs in the parent as results arrive. A worker
/// that dies gives done(i, "") and is replaced. The children die with the
/// parent (SIGTERM, which removes their temporary files). jobs >= 0 (0:
/// none local, then cluster must have other ranks). With a cluster (rank
/// 0 of an MPI run), each other rank is one more worker, served the same way.
/// group(i), when given, names task i's group (a batch's model): a worker
/// keeps to its group's tasks, in order, while there are any, then takes a
/// group nobody works on, and only then helps with the largest left; so
/// that workers do not set up the same model twice. Without it, the tasks
/// go in their order.
void RunInWorkers(const std::vector<std::size_t>& tasks,
  int jobs,
  const std::function<std::string(std::size_t)>& work,
  const std::function<void(std::size_t, const std::string&)>& done,
  Cluster* cluster = nullptr,
  const std::function<std::size_t(std::size_t)>& group = nullptr);
} // namespace meshmark
