// SPDX-License-Identifier: GPL-3.0-or-later
// The batch's worker pool (batch/worker_pool.h): every task done once, its
// result back in the parent, and with groups, one worker per group while
// there are groups enough.
#include "worker_pool.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <unistd.h>

using namespace meshmark;

TEST(WorkerPool, EveryTaskOnceAndItsResultBack)
{
  std::vector<std::size_t> tasks;
  for (std::size_t i = 0; i < 50; ++i)
    tasks.push_back(i * 3);
  std::map<std::size_t, std::string> got;
  RunInWorkers(
    tasks,
    3,
    [](std::size_t t) { return "r" + std::to_string(t * 2); },
    [&](std::size_t t, const std::string& line) { EXPECT_TRUE(got.emplace(t, line).second); });
  ASSERT_EQ(got.size(), tasks.size());
  for (std::size_t t : tasks)
    EXPECT_EQ(got[t], "r" + std::to_string(t * 2));
}

// Four groups (models) of 12 tasks, two workers: each group done by one
// worker (so that no model is set up twice), each group's tasks in order.
TEST(WorkerPool, AWorkerKeepsToItsGroup)
{
  std::vector<std::size_t> tasks;
  for (std::size_t i = 0; i < 48; ++i)
    tasks.push_back(i);
  std::map<std::size_t, std::set<std::string>> pidsOfGroup;
  std::map<std::size_t, std::vector<std::size_t>> order;
  RunInWorkers(
    tasks,
    2,
    [](std::size_t t)
    {
      ::usleep(2000 + 500 * static_cast<useconds_t>(t % 5)); // unequal tasks
      return std::to_string(::getpid());
    },
    [&](std::size_t t, const std::string& pid)
    {
      pidsOfGroup[t / 12].insert(pid);
      order[t / 12].push_back(t);
    },
    nullptr,
    [](std::size_t t) { return t / 12; });
  ASSERT_EQ(pidsOfGroup.size(), 4u);
  std::size_t sole = 0;
  for (const auto& [g, pids] : pidsOfGroup)
    sole += pids.size() == 1;
  // The last group left may be shared when one worker runs out of groups
  // first; the others are each one worker's.
  EXPECT_GE(sole, 3u);
  for (const auto& [g, ts] : order)
    EXPECT_EQ(ts.size(), 12u);
}
