// SPDX-License-Identifier: GPL-3.0-or-later
#include "worker_pool.h"

#include "cluster.h"

#include <algorithm>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <map>
#include <poll.h>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace meshmark
{
namespace
{
bool WriteAll(int fd, const std::string& s)
{
  std::size_t off = 0;
  while (off < s.size())
  {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads one line (without its newline); false at end of file.
bool ReadLine(int fd, std::string& buffer, std::string& line)
{
  for (;;)
  {
    const auto nl = buffer.find('\n');
    if (nl != std::string::npos)
    {
      line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      return true;
    }
    char b[65536];
    const ssize_t n = ::read(fd, b, sizeof b);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    buffer.append(b, static_cast<std::size_t>(n));
  }
}

constexpr std::size_t kNoGroup = static_cast<std::size_t>(-1);

struct Worker
{
  pid_t pid = -1;
  int to = -1, from = -1; // task pipe (parent writes), result pipe (parent reads)
  bool busy = false;
  std::size_t task = 0;
  std::size_t group = kNoGroup; // the group of its last task
  std::string buffer;
};

// The tasks by group, each group in the tasks' order: a worker keeps to its
// group while that has tasks, then takes a group nobody works on, and only
// then helps with the group that has the most left (so that two workers
// do not both set up the same model while another waits).
class TaskQueue
{
public:
  TaskQueue(const std::vector<std::size_t>& tasks,
    const std::function<std::size_t(std::size_t)>& group)
  {
    std::map<std::size_t, std::size_t> slot; // group -> its place
    for (const std::size_t t : tasks)
    {
      const std::size_t g = group ? group(t) : 0;
      auto it = slot.emplace(g, Groups.size()).first;
      if (it->second == Groups.size())
      {
        Groups.emplace_back();
        On.push_back(0);
      }
      Groups[it->second].push_back(t);
      ++Left;
    }
  }
  bool Empty() const { return Left == 0; }
  std::size_t Front(std::size_t current) const { return Groups[Choose(current)].front(); }
  // Takes the task Front(current) named; `current` becomes its group.
  void Pop(std::size_t& current)
  {
    const std::size_t g = Choose(current);
    if (g != current)
    {
      Leave(current);
      ++On[g];
      current = g;
    }
    Groups[g].pop_front();
    --Left;
  }
  void Leave(std::size_t& current)
  {
    if (current != kNoGroup)
      --On[current];
    current = kNoGroup;
  }

private:
  std::size_t Choose(std::size_t current) const
  {
    if (current != kNoGroup && !Groups[current].empty())
      return current;
    std::size_t best = kNoGroup;
    for (std::size_t g = 0; g < Groups.size(); ++g)
    {
      if (Groups[g].empty())
        continue;
      if (On[g] == 0)
        return g;
      if (best == kNoGroup || Groups[g].size() > Groups[best].size())
        best = g;
    }
    return best;
  }
  std::vector<std::deque<std::size_t>> Groups;
  std::vector<std::size_t> On; // workers whose last task was of the group
  std::size_t Left = 0;
};

[[noreturn]] void ChildLoop(int in, int out, const std::function<std::string(std::size_t)>& work)
{
  std::string buffer, line;
  while (ReadLine(in, buffer, line))
  {
    std::string result;
    try
    {
      result = work(static_cast<std::size_t>(std::stoull(line)));
    }
    catch (...)
    {
      result = "";
    }
    for (char& c : result)
      if (c == '\n')
        c = ' ';
    if (!WriteAll(out, result + "\n"))
      break;
  }
  ::_exit(0);
}

Worker Spawn(const std::function<std::string(std::size_t)>& work, const std::vector<Worker>& all)
{
  int down[2], up[2];
  if (::pipe(down) != 0 || ::pipe(up) != 0)
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error(std::string("cannot start a worker: ") + std::strerror(errno));
  if (pid == 0)
  {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) // the parent died before prctl took effect
      ::_exit(1);
    ::close(down[1]);
    ::close(up[0]);
    for (const auto& w : all) // the other workers' pipes are not ours
    {
      if (w.to >= 0)
        ::close(w.to);
      if (w.from >= 0)
        ::close(w.from);
    }
    ChildLoop(down[0], up[1], work);
  }
  ::close(down[0]);
  ::close(up[1]);
  Worker w;
  w.pid = pid;
  w.to = down[1];
  w.from = up[0];
  return w;
}

void Stop(Worker& w)
{
  if (w.to >= 0)
    ::close(w.to);
  if (w.from >= 0)
    ::close(w.from);
  w.to = w.from = -1;
  if (w.pid > 0)
  {
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR)
      ;
  }
  w.pid = -1;
}
} // namespace

void RunInWorkers(const std::vector<std::size_t>& tasks,
  int jobs,
  const std::function<std::string(std::size_t)>& work,
  const std::function<void(std::size_t, const std::string&)>& done,
  Cluster* cluster,
  const std::function<std::size_t(std::size_t)>& group)
{
  const int remotes = cluster ? cluster->Size() - 1 : 0;
  if (tasks.empty())
  {
    if (cluster)
      cluster->StopAll();
    return;
  }
  if (jobs < 1 && remotes < 1)
    jobs = 1;
  // A worker that has died must not kill the parent on its next write.
  struct sigaction ignore
  {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGPIPE, &ignore, &old);
  TaskQueue queue(tasks, group);
  std::vector<Worker> workers;
  std::vector<Worker> ranks(static_cast<std::size_t>(std::max(remotes, 0))); // busy, task
  const std::size_t n =
    std::min<std::size_t>(static_cast<std::size_t>(std::max(jobs, 0)), tasks.size());
  std::size_t outstanding = 0;
  auto finish = [&](Worker& w, const std::string& line)
  {
    if (!w.busy)
      return;
    w.busy = false;
    --outstanding;
    done(w.task, line);
  };
  try
  {
    for (std::size_t k = 0; k < n; ++k)
      workers.push_back(Spawn(work, workers));
    auto hand = [&](Worker& w)
    {
      if (queue.Empty() || w.busy)
        return true;
      const std::size_t t = queue.Front(w.group);
      if (!WriteAll(w.to, std::to_string(t) + "\n"))
        return false; // dead: the caller replaces it
      queue.Pop(w.group);
      w.busy = true;
      w.task = t;
      ++outstanding;
      return true;
    };
    auto handRemote = [&](int r)
    {
      Worker& w = ranks[static_cast<std::size_t>(r - 1)];
      if (queue.Empty() || w.busy)
        return;
      w.task = queue.Front(w.group);
      queue.Pop(w.group);
      w.busy = true;
      ++outstanding;
      cluster->SendTask(r, w.task);
    };
    for (int r = 1; r <= remotes; ++r)
      handRemote(r);
    for (auto& w : workers)
      hand(w);
    while (outstanding > 0)
    {
      std::vector<pollfd> fds;
      for (const auto& w : workers)
        fds.push_back({ w.from, POLLIN, 0 });
      // With other ranks, wake up often to look for their results.
      const int rc = ::poll(fds.data(), fds.size(), remotes > 0 ? 2 : -1);
      if (rc < 0 && errno != EINTR)
        throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      for (std::size_t k = 0; rc > 0 && k < workers.size(); ++k)
      {
        if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR)))
          continue;
        Worker& w = workers[k];
        char b[65536];
        const ssize_t got = ::read(w.from, b, sizeof b);
        if (got > 0)
          w.buffer.append(b, static_cast<std::size_t>(got));
        const bool dead = got == 0 || (got < 0 && errno != EINTR);
        for (auto nl = w.buffer.find('\n'); nl != std::string::npos; nl = w.buffer.find('\n'))
        {
          const std::string line = w.buffer.substr(0, nl);
          w.buffer.erase(0, nl + 1);
          finish(w, line);
        }
        if (dead)
        {
          finish(w, "");
          Stop(w);
          queue.Leave(w.group);
          if (!queue.Empty())
            w = Spawn(work, workers);
        }
        if (w.pid > 0 && !hand(w))
        {
          Stop(w);
          queue.Leave(w.group);
          w = Spawn(work, workers);
          hand(w);
        }
      }
      int r = 0;
      std::string line;
      while (remotes > 0 && cluster->TryReceiveResult(r, line))
        if (r >= 1 && r <= remotes)
        {
          finish(ranks[static_cast<std::size_t>(r - 1)], line);
          handRemote(r);
        }
      // Workers stopped for good (no more tasks) leave the poll set.
      workers.erase(
        std::remove_if(workers.begin(), workers.end(), [](const Worker& w) { return w.pid < 0; }),
        workers.end());
      if (remotes == 0 && workers.empty() && outstanding > 0)
        throw std::runtime_error("every worker died");
    }
  }
  catch (...)
  {
    for (auto& w : workers)
      Stop(w);
    if (cluster)
      cluster->StopAll();
    sigaction(SIGPIPE, &old, nullptr);
    throw;
  }
  for (auto& w : workers)
    Stop(w);
  if (cluster)
    cluster->StopAll();
  sigaction(SIGPIPE, &old, nullptr);
}
} // namespace meshmark
