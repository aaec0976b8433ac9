// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/file_policy.h"

#include "formats/safe_output.h"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <sys/stat.h>
#include <vector>

namespace meshmark
{
namespace
{
struct Entry
{
  std::string path, role;
  bool output = false;
  std::size_t scope = 0;
  bool secret = false; // a key file: read as a key and as nothing else
};

struct Ledger
{
  std::mutex mutex;
  std::vector<Entry> entries;
  std::vector<std::string> confine; // per open scope: "" or a real folder
};

Ledger& TheLedger()
{
  static Ledger l;
  return l;
}

std::string Base(const std::string& p)
{
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

std::string Real(const std::string& p)
{
  char* r = ::realpath(p.c_str(), nullptr);
  if (!r)
    return "";
  std::string s = r;
  std::free(r);
  return s;
}

// Throws when the output path is already another file of the run (the
// caller holds the mutex).
void CheckAgainstLedger(const Ledger& l, const std::string& path, const std::string& role)
{
  for (const auto& e : l.entries)
  {
    if (e.path == path && e.output)
      continue; // the same output written again
    if (!SameFile(e.path, path))
      continue;
    if (e.output)
      throw FilePolicyError(role + " " + path + " and " + e.role + " " + e.path +
                            " name the same file: give each output a file of its own");
    throw FilePolicyError(
      role + " " + path + " is " + e.role + " " + e.path + ": refusing to overwrite it");
  }
}
} // namespace

RunFiles::RunFiles()
{
  Ledger& l = TheLedger();
  std::lock_guard<std::mutex> lock(l.mutex);
  l.confine.push_back(l.confine.empty() ? "" : l.confine.back());
}

RunFiles::~RunFiles()
{
  Ledger& l = TheLedger();
  std::lock_guard<std::mutex> lock(l.mutex);
  const std::size_t depth = l.confine.size();
  while (!l.entries.empty() && l.entries.back().scope >= depth)
    l.entries.pop_back();
  l.confine.pop_back();
}

void RunFiles::ConfineOutputsTo(const std::string& dir)
{
  const std::string real = Real(dir);
  if (real.empty())
    throw FilePolicyError("the output folder " + dir + " does not exist");
  Ledger& l = TheLedger();
  std::lock_guard<std::mutex> lock(l.mutex);
  if (!l.confine.empty())
    l.confine.back() = real;
}

std::string RealLocation(const std::string& path)
{
  if (path.empty())
    return "";
  std::string full = path;
  if (full[0] != '/')
  {
    const std::string cwd = Real(".");
    if (cwd.empty())
      return "";
    full = (cwd == "/" ? "" : cwd) + "/" + path;
  }
  // The longest existing prefix resolved; the rest must be plain names.
  std::string head = full, rest;
  while (true)
  {
    const std::string r = Real(head);
    if (!r.empty())
      return (r == "/" ? (rest.empty() ? "/" : "") : r) + rest;
    const auto slash = head.find_last_of('/');
    if (slash == std::string::npos)
      return "";
    const std::string name = head.substr(slash + 1);
    if (name == "." || name == "..")
      return ""; // not resolvable without the folders it goes through
    if (!name.empty())
      rest = "/" + name + rest;
    if (slash == 0)
      return rest.empty() ? "/" : rest;
    head = head.substr(0, slash);
  }
}

bool IsWithin(const std::string& path, const std::string& dir)
{
  const std::string real = RealLocation(path), root = Real(dir);
  if (real.empty() || root.empty())
    return false;
  if (root == "/")
    return true;
  return real == root || real.compare(0, root.size() + 1, root + "/") == 0;
}

namespace
{
void Declare(const std::string& path, const std::string& role, bool secret)
{
  if (path.empty())
    return;
  Ledger& l = TheLedger();
  std::lock_guard<std::mutex> lock(l.mutex);
  if (l.confine.empty())
    return;
  // A key file is read as the key and as nothing else: a parser's message
  // about a file that is not a mesh quotes its first bytes.
  for (const auto& e : l.entries)
    if (!e.output && e.secret != secret && SameFile(e.path, path))
      throw FilePolicyError(secret ? "the key file " + path + " is " + e.role + " " + e.path +
                                       ": a key file is read as the key and as nothing else"
                                   : role + " " + path + " is the key file " + e.path +
                                       ": a key file is read as the key and as nothing else");
  // Reading back a file the run wrote is harmless; writing over one it
  // read is what CheckOutputFile refuses.
  for (const auto& e : l.entries)
    if ((e.path == path && e.secret == secret) || (e.output && SameFile(e.path, path)))
      return;
  l.entries.push_back({ path, role, false, l.confine.size(), secret });
}
} // namespace

void DeclareInputFile(const std::string& path, const std::string& role)
{
  Declare(path, role, false);
}

void DeclareKeyFile(const std::string& path)
{
  Declare(path, "the key file", true);
}

void CheckOutputFile(const std::string& path, const std::string& role)
{
  if (path.empty())
    throw FilePolicyError(role + ": no file name");
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw FilePolicyError(role + " " + path + " exists and is not a regular file (" +
                          (S_ISDIR(st.st_mode)     ? "a folder"
                            : S_ISFIFO(st.st_mode) ? "a pipe"
                            : S_ISCHR(st.st_mode)  ? "a character device"
                            : S_ISBLK(st.st_mode)  ? "a block device"
                                                   : "a socket or other special file") +
                          "): meshmark writes only regular files or new names");
  Ledger& l = TheLedger();
  std::lock_guard<std::mutex> lock(l.mutex);
  if (l.confine.empty())
    return;
  CheckAgainstLedger(l, path, role);
  const std::string& within = l.confine.back();
  if (!within.empty())
  {
    const std::string real = RealLocation(path);
    if (real.empty() || (within != "/" && real.compare(0, within.size() + 1, within + "/") != 0))
      throw FilePolicyError(role + " " + path + " lies outside the output folder " + within +
                            (real.empty() ? " (its folder does not exist)"
                                          : " (its real path is " + real + ": a link out of it?)"));
  }
  for (const auto& e : l.entries)
    if (e.path == path && e.output)
      return;
  l.entries.push_back({ path, role, true, l.confine.size() });
}

void CheckInputFile(const std::string& path,
  const std::string& within,
  const std::string& role,
  bool declare)
{
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw FilePolicyError(role + " " + path + " cannot be read (" + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode))
    throw FilePolicyError(
      role + " " + path + " is not a regular file (a device, a pipe or a folder)");
  if (!within.empty() && !IsWithin(path, within))
    throw FilePolicyError(role + " " + path + " lies outside the folder " + within +
                          " once its links are resolved: refused");
  if (declare)
    DeclareInputFile(path, role);
}
std::string ParentFolder(const std::string& p)
{
  const auto s = p.find_last_of('/');
  if (s == std::string::npos)
    return ".";
  return s == 0 ? "/" : p.substr(0, s);
}
} // namespace meshmark
