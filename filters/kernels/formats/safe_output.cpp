// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/safe_output.h"

#include "formats/file_policy.h"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <fstream>
#include <mutex>
#include <sys/stat.h>
#include <unistd.h>

namespace meshmark
{
namespace
{
// --- Who owns a temporary file ------------------------------------------------

std::string HostName()
{
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0)
    return "unknown";
  std::string h = buf;
  for (char& c : h)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.')
      c = '_'; // '-' separates the fields of the name
  return h.empty() ? "unknown" : h;
}

std::string BootId()
{
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id, out;
  std::getline(in, id);
  for (char c : id)
    if (std::isxdigit(static_cast<unsigned char>(c)) && out.size() < 12)
      out += c;
  return out.empty() ? "noboot" : out;
}

const std::string& Host()
{
  static const std::string h = HostName();
  return h;
}
const std::string& Boot()
{
  static const std::string b = BootId();
  return b;
}

std::pair<std::string, std::string> SplitPath(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos)
    return { ".", path };
  return { slash == 0 ? "/" : path.substr(0, slash), path.substr(slash + 1) };
}

// --- Temporary files a signal handler removes ---------------------------------

constexpr int kSlots = 256;
constexpr std::size_t kPathMax = 4096;
char SlotPath[kSlots][kPathMax];
volatile std::sig_atomic_t SlotUsed[kSlots];
std::mutex SlotMutex;

int RegisterTemp(const std::string& tmp)
{
  if (tmp.size() >= kPathMax)
    return -1;
  std::lock_guard<std::mutex> lock(SlotMutex);
  for (int i = 0; i < kSlots; ++i)
    if (!SlotUsed[i])
    {
      std::memcpy(SlotPath[i], tmp.c_str(), tmp.size() + 1);
      SlotUsed[i] = 1;
      return i;
    }
  return -1;
}

void ReleaseTemp(int slot)
{
  if (slot >= 0)
    SlotUsed[slot] = 0;
}

extern "C" void RemoveTempsAndDie(int sig)
{
  for (int i = 0; i < kSlots; ++i)
    if (SlotUsed[i])
      unlink(SlotPath[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// --- Writing -------------------------------------------------------------------

struct Pending
{
  std::string path, tmp;
  int slot = -1;
};

struct Group
{
  std::mutex mutex;
  bool open = false;
  std::vector<Pending> pending;
};
Group& TheGroup()
{
  static Group g;
  return g;
}

std::string Reason(int err)
{
  if (err == ENOSPC)
    return "disk full";
  if (err == EFBIG)
    return "file size limit reached";
  if (err == EDQUOT)
    return "disk quota exceeded";
  return std::strerror(err);
}

void FsyncFolder(const std::string& dir)
{
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0)
  {
    fsync(fd);
    close(fd);
  }
}

// Writes and syncs the temporary file; returns its registry slot.
int WriteTemp(const std::string& path,
  const std::string& tmp,
  const std::string& bytes,
  FileAccess access)
{
  const int slot = RegisterTemp(tmp);
  const int fd = open(tmp.c_str(),
    O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW,
    access == FileAccess::OwnerOnly ? 0600 : 0666);
  if (fd < 0)
  {
    const int err = errno;
    ReleaseTemp(slot);
    throw OutputError(path + ": cannot write (" + Reason(err) + ")");
  }
  // 0600 whatever the umask (which can only take bits away from it).
  if (access == FileAccess::OwnerOnly && fchmod(fd, 0600) != 0)
  {
    const int err = errno;
    close(fd);
    unlink(tmp.c_str());
    ReleaseTemp(slot);
    throw OutputError(path + ": cannot set its permissions (" + Reason(err) + ")");
  }
  auto fail = [&](int err)
  {
    close(fd);
    unlink(tmp.c_str());
    ReleaseTemp(slot);
    throw OutputError(path + ": write failed (" + Reason(err) +
                      "); the previous file, if any, is "
                      "untouched");
  };
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0)
  {
    const ssize_t n = write(fd, p, left);
    if (n < 0)
    {
      if (errno == EINTR)
        continue;
      fail(errno);
    }
    if (n == 0)
      fail(ENOSPC);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (fsync(fd) != 0 && errno != EINVAL && errno != EROFS)
    fail(errno);
  if (close(fd) != 0)
  {
    const int err = errno;
    unlink(tmp.c_str());
    ReleaseTemp(slot);
    throw OutputError(path + ": write failed (" + Reason(err) + ")");
  }
  return slot;
}

void RenameIntoPlace(const Pending& p)
{
  if (std::rename(p.tmp.c_str(), p.path.c_str()) != 0)
  {
    const int err = errno;
    unlink(p.tmp.c_str());
    ReleaseTemp(p.slot);
    throw OutputError(
      p.path + ": cannot rename the temporary file into place (" + Reason(err) + ")");
  }
  ReleaseTemp(p.slot);
  FsyncFolder(SplitPath(p.path).first);
}

struct Identity
{
  bool known = false;
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string name; // for a file that does not exist: its name in the folder
};

Identity IdentityOf(const std::string& path)
{
  Identity id;
  struct stat st;
  if (stat(path.c_str(), &st) == 0)
  {
    id.known = id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
    return id;
  }
  const auto [dir, name] = SplitPath(path);
  if (stat(dir.c_str(), &st) == 0)
  {
    id.known = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
    id.name = name;
  }
  return id;
}
} // namespace

bool SameFile(const std::string& a, const std::string& b)
{
  if (a == b)
    return true;
  const Identity x = IdentityOf(a), y = IdentityOf(b);
  if (!x.known || !y.known || x.exists != y.exists)
    return false;
  return x.dev == y.dev && x.ino == y.ino && x.name == y.name;
}

namespace
{
// The temporary files' prefix for a final name: "." + name + ".mmtmp-",
// with a name too long for the rest to fit NAME_MAX cut short and followed
// by a hash of the whole name (FNV-1a, 64 bits), so that two long names
// that share their start still get prefixes of their own.
std::string TempPrefix(const std::string& name)
{
  // The rest: host, boot id (12), pid (<= 10), counter (<= 10), dashes.
  const std::size_t rest = Host().size() + 12 + 10 + 10 + 3;
  const std::size_t fixed = 1 + std::string(".mmtmp-").size() + rest;
  const std::size_t room = NAME_MAX > fixed ? NAME_MAX - fixed : 0;
  if (name.size() <= room)
    return "." + name + ".mmtmp-";
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : name)
    h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  const std::size_t keep = room > 17 ? room - 17 : 0;
  return "." + name.substr(0, keep) + "~" + hex + ".mmtmp-";
}
} // namespace

std::string TempFileName(const std::string& path)
{
  static std::atomic<unsigned> counter{ 0 };
  const auto [dir, name] = SplitPath(path);
  const std::string prefix = path.find('/') == std::string::npos ? "" : dir + "/";
  return prefix + TempPrefix(name) + Host() + "-" + Boot() + "-" + std::to_string(getpid()) + "-" +
         std::to_string(counter++);
}

void RemoveStaleTempFiles(const std::string& path)
{
  const auto [dir, name] = SplitPath(path);
  const std::string prefix = TempPrefix(name);
  DIR* d = opendir(dir.c_str());
  if (!d)
    return;
  std::vector<std::string> stale;
  while (dirent* e = readdir(d))
  {
    const std::string n = e->d_name;
    if (n.compare(0, prefix.size(), prefix) != 0)
      continue;
    // host-boot-pid-n
    std::vector<std::string> f;
    std::size_t at = prefix.size();
    for (std::size_t dash; (dash = n.find('-', at)) != std::string::npos; at = dash + 1)
      f.push_back(n.substr(at, dash - at));
    f.push_back(n.substr(at));
    if (f.size() != 4 || f[0] != Host())
      continue; // another machine's: its owner may be alive
    const long pid = std::strtol(f[2].c_str(), nullptr, 10);
    const bool dead =
      f[1] != Boot() || (pid > 0 && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
    if (dead)
      stale.push_back((dir == "/" ? "" : dir) + "/" + n);
  }
  closedir(d);
  for (const auto& s : stale)
    unlink(s.c_str());
}

void WriteFileAtomically(const std::string& path, const std::string& bytes, FileAccess access)
{
  CheckOutputFile(path);
  RemoveStaleTempFiles(path);
  Pending p{ path, TempFileName(path), -1 };
  p.slot = WriteTemp(path, p.tmp, bytes, access);
  Group& g = TheGroup();
  {
    std::lock_guard<std::mutex> lock(g.mutex);
    if (g.open)
    {
      // A second write of the same file replaces the first (calibration
      // trials write the owner's record more than once).
      for (auto& q : g.pending)
        if (SameFile(q.path, path))
        {
          unlink(q.tmp.c_str());
          ReleaseTemp(q.slot);
          q = p;
          return;
        }
      g.pending.push_back(p);
      return;
    }
  }
  RenameIntoPlace(p);
}

OutputGroup::OutputGroup()
{
  Group& g = TheGroup();
  std::lock_guard<std::mutex> lock(g.mutex);
  g.open = true;
  g.pending.clear();
}

OutputGroup::~OutputGroup()
{
  Abort();
  Group& g = TheGroup();
  std::lock_guard<std::mutex> lock(g.mutex);
  g.open = false;
}

void OutputGroup::Commit()
{
  CommitOpenOutputGroup();
}

void OutputGroup::Abort()
{
  Group& g = TheGroup();
  std::lock_guard<std::mutex> lock(g.mutex);
  for (const auto& p : g.pending)
  {
    unlink(p.tmp.c_str());
    ReleaseTemp(p.slot);
  }
  g.pending.clear();
}

void CommitOpenOutputGroup()
{
  Group& g = TheGroup();
  std::lock_guard<std::mutex> lock(g.mutex);
  std::vector<Pending> todo;
  todo.swap(g.pending);
  for (std::size_t i = 0; i < todo.size(); ++i)
  {
    try
    {
      RenameIntoPlace(todo[i]);
    }
    catch (...)
    {
      for (std::size_t k = i + 1; k < todo.size(); ++k)
      {
        unlink(todo[k].tmp.c_str());
        ReleaseTemp(todo[k].slot);
      }
      throw;
    }
  }
}

void InstallTempFileCleanup()
{
  for (int sig : { SIGINT, SIGTERM, SIGHUP })
  {
    struct sigaction sa = {};
    sa.sa_handler = RemoveTempsAndDie;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
  }
}
} // namespace meshmark
