// SPDX-License-Identifier: GPL-3.0-or-later
#include "batch.h"

#include "calibration.h"
#include "cluster.h"
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "crypto/payload_codec.h"
#include "crypto/stage_key.h"
#include "description/method_description.h"
#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "licensee_names.h"
#include "mesh/mesh_cleaning.h"
#include "mesh/mesh_types.h"
#include "pipeline.h"
#include "registry.h"
#include "trace.h"
#include "trial_support.h"
#include "worker_pool.h"

#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshMarkWriter.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <glob.h>
#include <iostream>
#include <map>
#include <memory>
#include <sched.h>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

namespace meshmark
{
namespace
{
using nlohmann::json;

std::string Dirname(const std::string& p)
{
  const auto s = p.rfind('/');
  if (s == std::string::npos)
    return ".";
  return s == 0 ? "/" : p.substr(0, s);
}

std::string Join(const std::string& dir, const std::string& rel)
{
  if (!rel.empty() && rel[0] == '/')
    return rel;
  if (dir.empty() || dir == ".")
    return rel;
  return dir + "/" + rel;
}

// An absolute path without "." and ".." (lexically; links are kept).
std::string Absolute(const std::string& p)
{
  std::string full = p;
  if (full.empty() || full[0] != '/')
  {
    char cwd[4096];
    if (!::getcwd(cwd, sizeof cwd))
      throw OutputError(std::string("cannot read the working folder: ") + std::strerror(errno));
    full = std::string(cwd) + "/" + p;
  }
  std::vector<std::string> parts;
  std::stringstream ss(full);
  for (std::string part; std::getline(ss, part, '/');)
  {
    if (part.empty() || part == ".")
      continue;
    if (part == "..")
    {
      if (!parts.empty())
        parts.pop_back();
      continue;
    }
    parts.push_back(part);
  }
  std::string out;
  for (const auto& part : parts)
    out += "/" + part;
  return out.empty() ? "/" : out;
}

} // namespace

std::string RelativePath(const std::string& path, const std::string& dir)
{
  const std::string a = Absolute(path), b = Absolute(dir);
  auto split = [](const std::string& s)
  {
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string part; std::getline(ss, part, '/');)
      if (!part.empty())
        v.push_back(part);
    return v;
  };
  const auto pa = split(a), pb = split(b);
  std::size_t common = 0;
  while (common < pa.size() && common < pb.size() && pa[common] == pb[common])
    ++common;
  std::string rel;
  for (std::size_t i = common; i < pb.size(); ++i)
    rel += "../";
  for (std::size_t i = common; i < pa.size(); ++i)
    rel += pa[i] + (i + 1 < pa.size() ? "/" : "");
  return rel.empty() ? "." : rel;
}

namespace
{
// Creates dir and the folders above it that are missing. With a root (an
// existing folder above dir), every folder from the root down must stay
// within the root's real path: a link in the output tree that leads out
// of it is refused (FilePolicyError) before anything is created there.
void MakeDirs(const std::string& dir, const std::string& root = "")
{
  std::string path;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/')
    path = "/";
  while (std::getline(ss, part, '/'))
  {
    if (part.empty())
      continue;
    path += (path.empty() || path.back() == '/' ? "" : "/") + part;
    const bool below = !root.empty() && path.size() > root.size() &&
                       path.compare(0, root.size(), root) == 0 && path[root.size()] == '/';
    if (below && !IsWithin(Dirname(path), root))
      throw FilePolicyError("the folder " + Dirname(path) + " lies outside the output folder " +
                            root + " once its links are resolved: refused");
    if (::mkdir(path.c_str(), 0777) != 0 && errno != EEXIST)
      throw OutputError("cannot create the folder " + path + ": " + std::strerror(errno));
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      throw OutputError(path + " exists and is not a folder");
    if (below && !IsWithin(path, root))
      throw FilePolicyError("the folder " + path + " lies outside the output folder " + root +
                            " once its links are resolved: refused");
  }
}

std::string Lower(std::string s)
{
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The mesh extension of a catalogue file (".off" for "x.off.gz"), or ""
// for a file the reader does not read (vtkMeshMarkReader::FormatOf, the one
// rule: gzip for PLY and OFF only).
std::string MeshExtension(const std::string& name)
{
  const std::string f = vtkMeshMarkReader::FormatOf(name);
  return f.empty() ? "" : "." + f;
}

std::string Quoted(const std::string& s)
{
  return JsonText(json(s));
}

// ---------------------------------------------------------------- the job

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
  std::string key;
  std::vector<std::string> keys; // of key_files

  // The catalogue (or the suspects): names relative to dir, sorted.
  std::vector<std::string> inputs;
};

template<class T>
T Get(const json& j, const std::string& name, const std::string& what)
{
  try
  {
    return j.at(name).get<T>();
  }
  catch (const json::exception&)
  {
    throw JobError("job file: \"" + name + "\" must be " + what);
  }
}

std::vector<std::string> ExpandInputs(const Job& job)
{
  std::set<std::string> seen;
  std::vector<std::string> out;
  for (const auto& pattern : job.patterns)
  {
    if (pattern.empty())
      throw JobError("job file: an empty entry in \"inputs\"");
    if (pattern[0] == '/')
      throw JobError("job file: inputs are relative to the job file's folder: " + pattern);
    std::string rel = pattern;
    while (rel.compare(0, 2, "./") == 0)
      rel = rel.substr(2);
    std::vector<std::string> matched;
    glob_t g{};
    const std::string full = Join(job.dir, rel);
    const int rc = ::glob(full.c_str(), GLOB_NOSORT, nullptr, &g);
    if (rc == 0)
      for (std::size_t i = 0; i < g.gl_pathc; ++i)
        matched.push_back(g.gl_pathv[i]);
    ::globfree(&g);
    if (matched.empty())
      throw JobError("job file: no file matches \"" + pattern + "\"");
    std::sort(matched.begin(), matched.end());
    for (const auto& m : matched)
    {
      std::string name = m;
      const std::string prefix = job.dir == "." ? "" : job.dir + "/";
      if (!prefix.empty() && name.compare(0, prefix.size(), prefix) == 0)
        name = name.substr(prefix.size());
      if (name.find("../") == 0 || name.find("/../") != std::string::npos)
        throw JobError("job file: " + pattern + " names a file outside the job file's folder");
      struct stat st;
      if (::stat(m.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        continue; // a glob may match folders
      // The input policy: a regular file whose real path is in the job's
      // folder (a link out of it is refused, and nothing of it is read).
      try
      {
        CheckInputFile(m, job.dir, job.kind == "trace" ? "the suspect" : "the catalogue file");
      }
      catch (const FilePolicyError& e)
      {
        throw JobError(std::string("job file: ") + e.what());
      }
      if (MeshExtension(name).empty())
        throw JobError("job file: " + name + ": not a mesh file (accepted: " +
                       vtkMeshMarkReader::SupportedExtensions() + ")");
      for (unsigned char c : name)
        if (c < 0x20 || c == 0x7f)
          throw JobError("job file: an input name holds a control character");
      // The registry, the reports and the workers' messages are JSON text.
      if (!IsValidUtf8(name))
        throw JobError("job file: an input name is not UTF-8 text");
      const std::string real = RealLocation(m);
      if (seen.insert(real.empty() ? m : real).second)
        out.push_back(name);
    }
  }
  if (out.empty())
    throw JobError("job file: \"inputs\" match no mesh file");
  return out;
}

// The method's options as the stage parameters take them: names without
// dashes ("-" or "_"), values checked against the description and kept as
// the text Check gives; bits defaults to 64, ecc to false.
json CheckOptions(const MethodDescription& m, const json& given)
{
  if (!given.is_object())
    throw JobError("job file: \"options\" must be an object");
  const std::vector<ParamDescription> params = m.StageParams(ParamUse::Embed);
  json out = json::object();
  for (auto it = given.begin(); it != given.end(); ++it)
  {
    std::string name = it.key();
    std::replace(name.begin(), name.end(), '-', '_');
    const ParamDescription* p = nullptr;
    for (const auto& d : params)
      if (d.name == name)
        p = &d;
    if (!p || name == "key" || name == "key_file" || name == "payload" || name == "diagnostics" ||
        p->written)
    {
      std::string names;
      for (const auto& d : params)
        if (d.name != "key" && d.name != "key_file" && d.name != "payload" &&
            d.name != "diagnostics" && !d.written)
          names += (names.empty() ? "" : ", ") + d.name;
      throw JobError("job file: \"" + it.key() + "\" is not an option of " + m.name +
                     " in a batch (its options: " + names + ")");
    }
    std::string text;
    if (it->is_string())
      text = it->get<std::string>();
    else if (it->is_boolean())
      text = it->get<bool>() ? "true" : "false";
    else if (it->is_number())
      text = it->dump();
    else
      throw JobError("job file: option \"" + it.key() + "\" must be a string, number or boolean");
    try
    {
      out[name] = p->Check(text);
    }
    catch (const std::invalid_argument& e)
    {
      throw JobError(std::string("job file: option ") + e.what());
    }
  }
  if (!out.contains("bits"))
    out["bits"] = "64";
  if (!out.contains("ecc"))
    out["ecc"] = "false";
  return out;
}

// The extension of a model's copies: the input's format ("format":
// "same", .vtp for .js) or the one named.
std::string CopyExtension(const Job& job, const std::string& input)
{
  if (job.format != "same")
    return "." + job.format;
  const std::string e = MeshExtension(input);
  return e == ".js" ? ".vtp" : e;
}

// The files a job writes (its reports; an embed job's copies and records)
// and the registry, the job file and the key files are pairwise distinct:
// a registry named like a report or a copy would be overwritten by it.
// Compared by path with the links of their folders resolved, and by
// identity for the files there already (hard links).
void CheckJobFiles(const Job& job)
{
  const std::string out = RealLocation(job.out);
  const std::vector<std::string> reports =
    job.kind == "embed"
      ? std::vector<std::string>{ "batch-report.json", "batch-report.csv", "batch-report.md" }
      : std::vector<std::string>{ "trace-report.json", "trace-report.csv", "trace-report.md" };
  const std::set<std::string> models(job.inputs.begin(), job.inputs.end());
  // What a path under the output tree would be overwritten as, or "".
  auto writtenAs = [&](const std::string& path) -> std::string
  {
    const std::string c = RealLocation(path);
    if (c.size() <= out.size() + 1 || c.compare(0, out.size() + 1, out + "/") != 0)
      return "";
    const std::string rel = c.substr(out.size() + 1);
    for (const auto& r : reports)
      if (rel == r)
        return "the job's report " + Join(job.out, r);
    if (job.kind != "embed")
      return "";
    const auto slash = rel.rfind('/');
    if (slash == std::string::npos || !models.count(rel.substr(0, slash)))
      return "";
    const std::string name = rel.substr(slash + 1), model = rel.substr(0, slash);
    for (const auto& l : job.licensees)
      if (name == l + CopyExtension(job, model) || name == l + ".record.json")
        return "the copy or record " + CopyPath(job.out, model, l, name.substr(l.size()));
    return "";
  };
  std::vector<std::pair<std::string, std::string>> kept = { { job.file, "the job file" } };
  for (const auto& k : job.key_files)
    kept.push_back({ k, "the key file" });
  if (job.kind == "embed" || !job.registry.empty())
    kept.push_back({ job.registry, "the registry" });
  for (const auto& [path, what] : kept)
  {
    const std::string as = writtenAs(path);
    if (!as.empty())
      throw JobError("job file: " + what + " " + path + " is " + as +
                     ": the registry, the reports, the copies and the records of a job must be "
                     "files of their own");
    for (const auto& r : reports)
      if (SameFile(path, Join(job.out, r)))
        throw JobError("job file: " + what + " " + path + " is the job's report " +
                       Join(job.out, r) + " (a link?)");
  }
  for (std::size_t a = 0; a < kept.size(); ++a)
    for (std::size_t b = a + 1; b < kept.size(); ++b)
      if (kept[a].second != kept[b].second &&
          (RealLocation(kept[a].first) == RealLocation(kept[b].first) ||
            SameFile(kept[a].first, kept[b].first)))
        throw JobError("job file: " + kept[a].second + " " + kept[a].first + " and " +
                       kept[b].second + " " + kept[b].first + " are the same file");
  for (const auto& in : job.inputs)
  {
    if (RealLocation(Join(job.dir, in)) == RealLocation(job.registry) ||
        SameFile(Join(job.dir, in), job.registry))
      throw JobError("job file: the registry " + job.registry + " is the input " + in);
    // A key file read as a mesh would have its bytes quoted in a message.
    for (const auto& k : job.key_files)
      if (SameFile(Join(job.dir, in), k))
        throw JobError("job file: the key file " + k + " is the input " + in +
                       ": a key file is read as the key and as nothing else");
  }
}

Job ParseJob(const std::string& file)
{
  Job job;
  job.file = file;
  job.dir = Dirname(file);
  std::string text;
  try
  {
    text = ReadFileBytes(file, std::uint64_t(64) << 20);
  }
  catch (const InputError& e)
  {
    throw JobError(e.what());
  }
  std::string why;
  json j = ParseJsonBounded(text, kMaxJsonDepth, &why);
  if (j.is_discarded() || !j.is_object())
    throw JobError(
      "job file " + file + " is not a JSON object" + (why.empty() ? "" : " (" + why + ")"));
  static const std::set<std::string> known = { "kind",
    "inputs",
    "out",
    "registry",
    "key_file",
    "licensees",
    "method",
    "options",
    "target_mrms",
    "format",
    "merge_points",
    "false_accusation",
    "description" };
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key()))
      throw JobError("job file: unknown key \"" + it.key() + "\"");
  for (const char* k : { "kind", "inputs", "out", "key_file" })
    if (!j.contains(k))
      throw JobError(std::string("job file: \"") + k + "\" is required");
  job.kind = Get<std::string>(j, "kind", "\"embed\" or \"trace\"");
  if (job.kind != "embed" && job.kind != "trace")
    throw JobError("job file: \"kind\" must be \"embed\" or \"trace\", not " + Quoted(job.kind));
  if (j["inputs"].is_string())
    job.patterns = { j["inputs"].get<std::string>() };
  else
    job.patterns = Get<std::vector<std::string>>(j, "inputs", "a list of files or globs");
  job.out = Get<std::string>(j, "out", "a folder");
  if (job.out.empty())
    throw JobError("job file: \"out\" is empty");
  {
    std::stringstream parts(job.out);
    for (std::string part; std::getline(parts, part, '/');)
      if (part == "..")
        throw JobError("job file: \"out\" must not go up a folder (\"..\"): " + Quoted(job.out));
  }
  if (j["key_file"].is_array() && job.kind == "trace")
  {
    for (const auto& k : Get<std::vector<std::string>>(j, "key_file", "a file name or a list"))
      job.key_files.push_back(Join(job.dir, k));
    if (job.key_files.empty())
      throw JobError("job file: \"key_file\" is an empty list");
    job.key_file = job.key_files.front();
  }
  else
  {
    job.key_file = Join(job.dir,
      Get<std::string>(
        j, "key_file", job.kind == "trace" ? "a file name or a list of them" : "a file name"));
    job.key_files = { job.key_file };
  }
  if (j.contains("registry"))
    job.registry = Join(job.dir, Get<std::string>(j, "registry", "a file name"));
  else if (job.kind == "embed")
    job.registry = Join(Join(job.dir, job.out), "registry.sqlite");
  else
    throw JobError("job file: a trace job needs \"registry\" (the embed job's)");
  job.out = Join(job.dir, job.out);
  if (job.kind == "embed")
  {
    for (const char* k : { "licensees", "method" })
      if (!j.contains(k))
        throw JobError(std::string("job file: an embed job needs \"") + k + "\"");
    job.licensees = Get<std::vector<std::string>>(j, "licensees", "a list of names");
    if (job.licensees.empty())
      throw JobError("job file: \"licensees\" is empty");
    std::map<std::string, std::string> names; // folded -> as listed
    for (const auto& l : job.licensees)
    {
      try
      {
        CheckLicenseeName(l);
        auto [it, fresh] = names.emplace(FoldLicenseeName(l), l);
        if (!fresh)
          throw std::invalid_argument(
            "licensee " + Quoted(l) + " is listed twice (as " + Quoted(it->second) +
            "; names are compared after Unicode normalisation and case folding)");
      }
      catch (const std::invalid_argument& e)
      {
        throw JobError(std::string("job file: ") + e.what());
      }
    }
    job.method = Get<std::string>(j, "method", "a method name");
    const MethodDescription* m = FindMethod(job.method);
    if (!m)
      throw JobError(
        "job file: unknown method " + Quoted(job.method) + " (methods: " + MethodNames() + ")");
    job.options = CheckOptions(*m, j.value("options", json::object()));
    // Marking on the welded surface (split seams stay closed in the
    // copies): kept with the options, so that a trace reads the same way.
    if (j.contains("merge_points") && Get<bool>(j, "merge_points", "true or false"))
      job.options["merge_points"] = "true";
    if (j.contains("target_mrms"))
    {
      job.target_mrms = Get<double>(j, "target_mrms", "a number (MRMS in %)");
      if (!(job.target_mrms >= 1e-6 && job.target_mrms <= 10))
        throw JobError("job file: \"target_mrms\" must be in [1e-06, 10] (%)");
      if (job.options.contains("strength"))
        throw JobError("job file: give \"target_mrms\" or the option \"strength\", not both");
    }
    if (j.contains("format"))
    {
      job.format = Lower(Get<std::string>(j, "format", "an output extension or \"same\""));
      if (!job.format.empty() && job.format[0] == '.')
        job.format = job.format.substr(1);
      // An extension alone: letters and digits, one the writer knows.
      const bool word = !job.format.empty() && job.format.size() <= 8 &&
                        std::all_of(job.format.begin(),
                          job.format.end(),
                          [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; });
      if (job.format != "same" &&
          (!word || vtkMeshMarkWriter::FormatOf("x." + job.format) != job.format))
        throw JobError("job file: \"format\": unknown output format " + Quoted(job.format) +
                       " (accepted: same, " + vtkMeshMarkWriter::SupportedExtensions() + ")");
    }
    const std::size_t bits = std::stoul(job.options["bits"].get<std::string>());
    const bool ecc = job.options["ecc"] == "true";
    std::size_t payload = bits;
    try
    {
      if (ecc)
        payload = EccPayloadBits(bits);
    }
    catch (const std::invalid_argument& e)
    {
      throw JobError(std::string("job file: ") + e.what());
    }
    if (job.licensees.size() > MaxLicensees(payload))
      throw JobError("job file: " + std::to_string(job.licensees.size()) + " licensees need more " +
                     "than " + std::to_string(payload) + " payload bits (at most " +
                     std::to_string(MaxLicensees(payload)) + " licensees): raise \"bits\"");
  }
  else
  {
    for (const char* k :
      { "licensees", "method", "options", "target_mrms", "format", "merge_points" })
      if (j.contains(k))
        throw JobError(std::string("job file: \"") + k + "\" belongs to an embed job");
    if (j.contains("false_accusation"))
    {
      job.false_accusation = Get<double>(j, "false_accusation", "a probability");
      if (!(job.false_accusation > 0 && job.false_accusation < 1))
        throw JobError("job file: \"false_accusation\" must be in (0, 1)");
    }
  }
  job.inputs = ExpandInputs(job);
  for (const auto& k : job.key_files)
  {
    // Only a regular file: a pipe without a writer would block for ever.
    struct stat st;
    if (::stat(k.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw InputError("key file " + k + " is not a regular file (a pipe or a device?)");
    job.keys.push_back(ReadKeyFile(k)); // InputError: exit 3
  }
  job.key = job.keys.front();
  CheckJobFiles(job);
  return job;
}

// ------------------------------------------------------------ progress

class Progress
{
public:
  Progress(bool on, std::size_t total, const std::string& what)
    : On(on && total > 0)
    , Total(total)
    , What(what)
    , Start(std::chrono::steady_clock::now())
    , Tty(::isatty(2))
  {
    Show();
  }
  void Step(bool failed)
  {
    ++Done;
    Failed += failed ? 1 : 0;
    Show();
  }
  void Finish()
  {
    if (On && Tty)
      std::cerr << "\n";
  }

private:
  static std::string Clock(double s)
  {
    const long t = static_cast<long>(std::lround(s));
    char b[32];
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    return b;
  }
  void Show()
  {
    if (!On)
      return;
    const double el =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
    const std::size_t pct = Done * 100 / Total;
    // Not on a terminal: a line per 10 %, and the last.
    if (!Tty && Done != Total && pct / 10 == LastDecile)
      return;
    LastDecile = pct / 10;
    const int width = 30;
    const int fill = static_cast<int>(Done * width / Total);
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar += std::string(static_cast<std::size_t>(width - fill), '.');
    std::string left =
      Done == 0 ? "?" : Clock(el / static_cast<double>(Done) * static_cast<double>(Total - Done));
    std::cerr << (Tty ? "\r" : "") << "batch: [" << bar << "] " << Done << "/" << Total << " "
              << What << (Failed ? ", " + std::to_string(Failed) + " failed" : "") << ", "
              << Clock(el) << " elapsed, " << left << " left" << (Tty ? "   " : "\n") << std::flush;
  }
  bool On;
  std::size_t Total, Done = 0, Failed = 0;
  std::size_t LastDecile = 100;
  std::string What;
  std::chrono::steady_clock::time_point Start;
  bool Tty;
};

int WorkerCount(int jobs, std::size_t tasks)
{
  int n = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return static_cast<int>(
    std::min<std::size_t>(static_cast<std::size_t>(n), std::max<std::size_t>(tasks, 1)));
}

// Threads per worker: the cores shared among the workers (the output does
// not depend on it).
void SetWorkerThreads(int workers)
{
  // Once per process: the count does not change, and TBB warns about
  // repeated requests.
  static const bool done = [&]
  {
    // The cores this process may run on (mpirun binds a rank to some).
    cpu_set_t set;
    CPU_ZERO(&set);
    int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (sched_getaffinity(0, sizeof set, &set) == 0)
      cores = std::max(1, CPU_COUNT(&set));
    const int threads = std::max(1, cores / std::max(1, workers));
    if (threads < cores)
      vtkSMPTools::Initialize(threads);
    return true;
  }();
  (void)done;
}

json ErrorResult(const std::string& kind, const std::string& what)
{
  return { { "ok", false }, { "kind", kind }, { "error", what } };
}

void WriteReports(const std::string& base,
  const json& report,
  const std::string& csv,
  const std::string& md)
{
  OutputGroup g;
  WriteFileAtomically(base + ".json", JsonText(report, 2) + "\n");
  WriteFileAtomically(base + ".csv", csv);
  WriteFileAtomically(base + ".md", md);
  g.Commit();
}

// A markdown table cell: a '|' escaped, line breaks as spaces (a suspect's
// file name or an error message may hold either).
std::string Md(const std::string& s)
{
  std::string out;
  for (char c : s)
    out += c == '|'                   ? std::string("\\|")
           : (c == '\n' || c == '\r') ? std::string(" ")
                                      : std::string(1, c);
  return out;
}

std::string Csv(const std::string& s)
{
  if (s.find_first_of(",\"\n\r") == std::string::npos)
    return s;
  std::string q = "\"";
  for (char c : s)
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// ------------------------------------------------------------ embed jobs

struct EmbedWorker
{
  const Job& job;
  const std::vector<LicenseeRow>& licensees; // in the job's order
  std::size_t payload_bits;

  // The pipeline of the model last worked on (reused for its next licensee).
  std::size_t model = static_cast<std::size_t>(-1);
  std::unique_ptr<Pipeline> pipeline;
  ModelRow row;

  std::string OutputExt(const std::string& input) const { return CopyExtension(job, input); }
  std::string Codeword(std::size_t licensee) const
  {
    return BitsToHex(LicenseeCodeword(
      job.key, static_cast<std::size_t>(licensees[licensee].codeword_index), payload_bits));
  }
  bool Private() const { return !GetMethod(job.method).blind; }

  // The pipeline and the model's row for model m (kept while the worker
  // stays on that model). output and record: the first task's files.
  void Prepare(std::size_t m, const std::string& record, const std::string& output)
  {
    if (m == model && pipeline)
      return;
    pipeline.reset();
    model = m;
    const std::string& name = job.inputs[m];
    const std::string input = Join(job.dir, name);
    json opts = job.options;
    const bool merge = opts.contains("merge_points");
    opts.erase("merge_points"); // the sanitizer's and the restore's, not the method's
    if (!record.empty())
      opts["record"] = record;
    const Variables v = { { "input", input },
      { "method", job.method },
      { "key", job.key },
      { "options", JsonText(opts) },
      { "payload", Codeword(0) },
      { "output", output },
      { "merge_points", merge ? "true" : "false" } };
    pipeline = std::make_unique<Pipeline>(ShippedPipeline("embed-copy"), v);
    if (job.target_mrms > 0)
    {
      // One strength per model, calibrated with the first codeword,
      // whoever the worker serves first: the same in every run.
      pipeline->SetParameter("embed", "payload", Codeword(0));
      CalibratePipelineToMrms(*pipeline, job.target_mrms);
    }
    pipeline->UpdateChecked("sanitize");
    const ShapeSummary s = SummarizeShape(
      vtkPolyData::SafeDownCast(pipeline->Stage("sanitize")->GetOutputDataObject(0)));
    const std::string bytes = ReadFileBytes(input);
    row = ModelRow{ name,
      Sha256Hex(bytes),
      static_cast<std::int64_t>(bytes.size()),
      s.vertices,
      s.faces,
      s.diagonal,
      s.area,
      s.DescriptorJson() };
  }

  template<typename F>
  json Guarded(F&& work)
  {
    try
    {
      return work();
    }
    catch (const RunError& e)
    {
      pipeline.reset(); // a failed model is read again for its next task
      return ErrorResult(e.kind == RunError::Input    ? "input"
                         : e.kind == RunError::Output ? "output"
                                                      : "processing",
        e.what());
    }
    catch (const InputError& e)
    {
      pipeline.reset();
      return ErrorResult("input", e.what());
    }
    catch (const OutputError& e)
    {
      pipeline.reset();
      return ErrorResult("output", e.what());
    }
    catch (const FilePolicyError& e)
    {
      pipeline.reset();
      return ErrorResult("output", e.what());
    }
    catch (const std::exception& e)
    {
      pipeline.reset();
      return ErrorResult("processing", e.what());
    }
  }

  // The owner's reference readings of model m (blind methods): the model
  // marked as its copies are (same options and strength) with the
  // reference pattern and with its complement, as raw bits (no error
  // correction), each read back from the marked (sanitized) mesh. Nothing
  // is written.
  json RunReference(std::size_t m)
  {
    return Guarded(
      [&]
      {
        const std::string& name = job.inputs[m];
        Prepare(m, "", CopyPath(job.out, name, licensees.front().name, OutputExt(name)));
        const MethodDescription& method = GetMethod(job.method);
        const std::string options = JsonText(job.options);
        const std::size_t bits = std::stoul(job.options["bits"].get<std::string>());
        ReferenceRow ref{ name, job.method, options, {}, {} };
        pipeline->SetParameter("embed", "ecc", "false");
        for (const bool complement : { false, true })
        {
          pipeline->SetParameter("embed", "payload", ReferencePatternHex(bits, complement));
          pipeline->UpdateChecked("embed");
          auto* marked =
            vtkPolyData::SafeDownCast(pipeline->Stage("embed")->GetOutputDataObject(0));
          auto soft =
            ReadSoftValues(method, ExtractionOptions(method, options), job.key, "", marked).front();
          (complement ? ref.complement : ref.pattern) = soft;
        }
        pipeline->SetParameter("embed", "ecc", job.options["ecc"].get<std::string>());
        return json{ { "ok", true }, { "model", row }, { "reference", ref } };
      });
  }

  json Run(std::size_t task)
  {
    if (task >= job.inputs.size() * licensees.size())
      return RunReference(task - job.inputs.size() * licensees.size());
    const std::size_t m = task / licensees.size(), l = task % licensees.size();
    const std::string& name = job.inputs[m];
    const std::string input = Join(job.dir, name);
    const std::string& who = licensees[l].name;
    // Registered relative to the registry's folder (so that a trace finds
    // the records wherever the tree is moved with its registry).
    const std::string output = CopyPath(job.out, name, who, OutputExt(name));
    const std::string record = Private() ? CopyPath(job.out, name, who, ".record.json") : "";
    const std::string base = Dirname(job.registry);
    const std::string outName = RelativePath(output, base);
    const std::string recName = record.empty() ? "" : RelativePath(record, base);
    return Guarded(
      [&]
      {
        RunFiles task; // the model and the copy's files, checked and then forgotten
        MakeDirs(Dirname(output), job.out);
        Prepare(m, record, output);
        pipeline->SetParameter("embed", "payload", Codeword(l));
        pipeline->SetParameter("writer", "file", output);
        if (!record.empty())
          pipeline->SetParameter("embed", "record", record);
        {
          OutputGroup group;
          pipeline->Run(false);
          group.Commit();
        }
        auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(pipeline->Stage("embed"));
        CopyRow copy;
        copy.model = name;
        copy.licensee = who;
        copy.method = job.method;
        copy.options = JsonText(job.options);
        copy.strength = e->GetStrengthUsed();
        copy.unreached_bits = e->GetUnreachedBits();
        copy.codeword = Codeword(l);
        copy.output = outName;
        copy.output_sha256 = Sha256Hex(ReadFileBytes(output));
        copy.record = recName;
        copy.record_sha256 = record.empty() ? "" : Sha256Hex(ReadFileBytes(record));
        json result{ { "ok", true }, { "model", row }, { "copy", copy } };
        const SeamGaps seams = trials::OpenedSeams(
          vtkPolyData::SafeDownCast(pipeline->Stage("sanitize")->GetOutputDataObject(0)),
          vtkPolyData::SafeDownCast(e->GetOutputDataObject(0)));
        if (seams.opened > 0)
          result["seams_opened"] = { { "vertices", seams.opened },
            { "widest_percent", seams.widest } };
        return result;
      });
  }
};

// The ranks of an MPI run share rank 0's preparation: what prepare()
// returns reaches every rank; a failure reaches them as {"ok": false}.
json ShareSetup(Cluster* cluster, const std::function<json()>& prepare)
{
  json setup;
  try
  {
    setup = prepare();
    setup["ok"] = true;
  }
  catch (...)
  {
    if (cluster)
      cluster->Broadcast(R"({"ok":false})");
    throw;
  }
  if (cluster)
    cluster->Broadcast(JsonText(setup));
  return setup;
}

json LicenseesJson(const std::vector<LicenseeRow>& rows)
{
  json j = json::array();
  for (const auto& l : rows)
    j.push_back({ { "name", l.name }, { "codeword_index", l.codeword_index } });
  return j;
}

std::vector<LicenseeRow> LicenseesFromJson(const json& j)
{
  std::vector<LicenseeRow> rows;
  for (const auto& l : j)
    rows.push_back({ l.at("name").get<std::string>(), l.at("codeword_index").get<std::int64_t>() });
  return rows;
}

std::size_t PayloadBits(const Job& job)
{
  const std::size_t bits = std::stoul(job.options["bits"].get<std::string>());
  return job.options["ecc"] == "true" ? EccPayloadBits(bits) : bits;
}

// Local workers and, in an MPI run, one per other rank.
int LocalWorkers(const BatchOptions& o, std::size_t tasks)
{
  if (o.cluster && o.cluster->Size() > 1)
    return o.jobs > 0 ? o.jobs : 1;
  return WorkerCount(o.jobs, tasks);
}

std::string TraceOne(const Job& job, const TraceCatalogue& catalogue, std::size_t t)
{
  try
  {
    RunFiles task;
    TraceResult r =
      TraceSuspect(Join(job.dir, job.inputs[t]), catalogue, job.keys, job.false_accusation);
    json j = r.ToJson();
    j["ok"] = true;
    return JsonText(j);
  }
  catch (const RunError& e)
  {
    return JsonText(ErrorResult(e.kind == RunError::Input ? "input" : "processing", e.what()));
  }
  catch (const std::exception& e)
  {
    return JsonText(ErrorResult("processing", e.what()));
  }
}

bool IsFolder(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// The registry of a job, opened (create: or made) for its key or, for a
// trace, for whichever of its keys made it; then checked against
// --expect-head. Its warnings go to stderr.
std::unique_ptr<Registry> OpenJobRegistry(const Job& job, const BatchOptions& o, bool create)
{
  std::string key = job.key;
  if (!create && job.keys.size() > 1)
  {
    const std::string stored = Registry::StoredKeyFingerprint(job.registry);
    for (const auto& k : job.keys)
      if (MacEqual(KeyFingerprint(k), stored))
        key = k;
  }
  struct stat st;
  if (!o.expect_head.empty() && ::lstat(job.registry.c_str(), &st) != 0)
    throw RegistryError("registry " + job.registry +
                        " does not exist, but --expect-head names a registry with " +
                        std::to_string(RegistryHead::Parse(o.expect_head).seq) + " commits");
  auto r = std::make_unique<Registry>(job.registry, key, create);
  if (!o.expect_head.empty())
    r->CheckDescendsFrom(RegistryHead::Parse(o.expect_head));
  for (const auto& w : r->Warnings())
    std::cerr << "meshmark: warning: registry " << job.registry << ": " << w << "\n";
  return r;
}

// Rank 0's preparation of an embed job: the output tree checked, the
// registry opened, the job's licensees registered (in the job's order).
// A job refused here leaves nothing made but the registry's folder.
json PrepareEmbed(const Job& job,
  const BatchOptions& o,
  std::unique_ptr<Registry>& registryPtr,
  std::vector<LicenseeRow>& all)
{
  const std::string out = RealLocation(job.out);
  for (const auto& in : job.inputs)
  {
    const std::string r = RealLocation(Join(job.dir, in));
    if (r.compare(0, out.size() + 1, out + "/") == 0)
      throw JobError("job file: the output folder " + job.out + " holds the input " + in +
                     ": give \"out\" a folder of its own");
  }
  if (!IsFolder(Dirname(job.registry)))
    MakeDirs(Dirname(job.registry));
  registryPtr = OpenJobRegistry(job, o, true);
  // The codeword indices the job's new licensees would get, checked
  // before any is registered.
  const std::size_t payload = PayloadBits(job);
  {
    std::set<std::string> registered;
    for (const auto& l : registryPtr->Licensees())
      registered.insert(l.name);
    std::size_t count = registered.size();
    for (const auto& n : job.licensees)
      count += registered.count(n) ? 0 : 1;
    if (count > MaxLicensees(payload))
      throw JobError("job file: the registry would hold " + std::to_string(count) + " licensees; " +
                     std::to_string(payload) + " payload bits serve at most " +
                     std::to_string(MaxLicensees(payload)));
  }
  try
  {
    all = registryPtr->AddLicensees(job.licensees);
  }
  catch (const std::invalid_argument& e)
  {
    throw JobError(std::string("job file: ") + e.what());
  }
  MakeDirs(job.out);
  std::map<std::string, LicenseeRow> byName;
  for (const auto& l : all)
    byName[l.name] = l;
  std::vector<LicenseeRow> licensees;
  for (const auto& n : job.licensees)
    licensees.push_back(byName.at(n));
  for (const auto& l : licensees)
    if (static_cast<std::size_t>(l.codeword_index) >= MaxLicensees(payload))
      throw JobError("job file: the registry already holds " + std::to_string(all.size()) +
                     " licensees; " + std::to_string(payload) + " payload bits serve at most " +
                     std::to_string(MaxLicensees(payload)));

  return { { "licensees", LicenseesJson(licensees) } };
}

BatchOutcome RunEmbedJob(const Job& job, const BatchOptions& o)
{
  // The job's files: what it reads (the job file, the key, the registry)
  // and, once the output tree is there, every output confined to it.
  RunFiles files;
  DeclareInputFile(job.file, "the job file");
  DeclareKeyFile(job.key_file);
  DeclareInputFile(job.registry, "the registry");
  std::unique_ptr<Registry> registryPtr;
  std::vector<LicenseeRow> all;
  const json setup = ShareSetup(o.cluster, [&] { return PrepareEmbed(job, o, registryPtr, all); });
  Registry& registry = *registryPtr;
  files.ConfineOutputsTo(job.out);
  const std::vector<LicenseeRow> licensees = LicenseesFromJson(setup["licensees"]);
  const std::size_t payload = PayloadBits(job);
  EmbedWorker worker{ job, licensees, payload };
  const std::string options = JsonText(job.options);
  // Resume: a copy is done when the registry has it, the model is
  // unchanged and the file on disk is the one registered.
  std::vector<std::size_t> tasks;
  std::size_t skipped = 0;
  std::map<std::string, std::string> inputSha;
  for (std::size_t m = 0; m < job.inputs.size(); ++m)
  {
    const auto model = registry.FindModel(job.inputs[m]);
    for (std::size_t l = 0; l < licensees.size(); ++l)
    {
      const std::size_t t = m * licensees.size() + l;
      std::optional<CopyRow> c;
      if (model)
        c = registry.FindCopy(job.inputs[m], licensees[l].name, job.method, options);
      bool done = false;
      if (c)
      {
        try
        {
          if (!inputSha.count(job.inputs[m]))
            inputSha[job.inputs[m]] = Sha256Hex(ReadFileBytes(Join(job.dir, job.inputs[m])));
          // The registered files, read through the input policy: regular
          // files in the output tree (a link put there is not followed).
          auto registered = [&](const std::string& rel)
          {
            const std::string path = Join(Dirname(job.registry), rel);
            CheckInputFile(path, job.out, "the registered copy", false);
            return Sha256Hex(ReadFileBytes(path));
          };
          done = inputSha[job.inputs[m]] == model->sha256 &&
                 registered(c->output) == c->output_sha256 &&
                 (c->record.empty() || registered(c->record) == c->record_sha256);
        }
        catch (const FilePolicyError&)
        {
          done = false;
        }
        catch (const InputError&)
        {
          done = false;
        }
      }
      if (done)
        ++skipped;
      else
        tasks.push_back(t);
    }
  }
  // The owner's reference readings, one task per model (blind methods):
  // done when registered for this model, method and options and the
  // model is unchanged. Each goes before its model's copies, so that the
  // worker that takes it goes on with the same pipeline.
  std::size_t referencesMade = 0, referencesDone = 0;
  if (GetMethod(job.method).blind && !licensees.empty())
  {
    std::vector<std::size_t> ordered;
    std::size_t next = 0;
    for (std::size_t m = 0; m < job.inputs.size(); ++m)
    {
      const auto model = registry.FindModel(job.inputs[m]);
      bool done = false;
      if (model && registry.FindReference(job.inputs[m], job.method, options, ""))
      {
        try
        {
          if (!inputSha.count(job.inputs[m]))
            inputSha[job.inputs[m]] = Sha256Hex(ReadFileBytes(Join(job.dir, job.inputs[m])));
          done = inputSha[job.inputs[m]] == model->sha256;
        }
        catch (const InputError&)
        {
        }
      }
      if (done)
        ++referencesDone;
      else
        ordered.push_back(job.inputs.size() * licensees.size() + m);
      while (next < tasks.size() && tasks[next] < (m + 1) * licensees.size())
        ordered.push_back(tasks[next++]);
    }
    tasks = ordered;
  }
  const std::size_t copyTasks = job.inputs.size() * licensees.size();

  const int workers = LocalWorkers(o, tasks.size());
  const int ranks = o.cluster ? o.cluster->Size() : 1;
  Progress progress(o.progress,
    static_cast<std::size_t>(
      std::count_if(tasks.begin(), tasks.end(), [&](std::size_t t) { return t < copyTasks; })),
    "copies");
  std::map<std::size_t, json> failures;
  std::set<std::size_t> warnedSeams; // models whose opened seams were reported
  std::size_t made = 0;
  RunInWorkers(
    tasks,
    workers,
    [&](std::size_t t)
    {
      SetWorkerThreads(workers);
      return JsonText(worker.Run(t));
    },
    [&](std::size_t t, const std::string& line)
    {
      json r = ParseJsonBounded(line);
      if (line.empty() || r.is_discarded() || !r.is_object())
        r = ErrorResult("processing", "the worker died on this copy");
      if (r.value("ok", false) && r.contains("seams_opened") && r["seams_opened"].is_object() &&
          warnedSeams.insert(t / std::max<std::size_t>(1, licensees.size())).second)
        std::cerr << "meshmark: warning: " << job.inputs[t / licensees.size()] << ": "
                  << trials::OpenedSeamsText(r["seams_opened"].value("vertices", std::size_t{ 0 }),
                       r["seams_opened"].value("widest_percent", 0.0))
                  << "; \"merge_points\": true in the job closes them\n";
      if (r.value("ok", false))
      {
        ModelRow model;
        CopyRow copy;
        ReferenceRow reference;
        try
        {
          model = r.at("model").get<ModelRow>();
          if (t < copyTasks)
            copy = r.at("copy").get<CopyRow>();
          else
            reference = r.at("reference").get<ReferenceRow>();
        }
        catch (const json::exception&)
        {
          r = ErrorResult("processing", "a worker's result is malformed");
        }
        try
        {
          if (r.value("ok", false) && t >= copyTasks)
          {
            registry.RecordReference(model, reference);
            ++referencesMade;
          }
          else if (r.value("ok", false))
          {
            registry.RecordCopy(model, copy); // after the file's rename: see docs/batch.md
            ++made;
          }
        }
        catch (const RegistryError& e)
        {
          r = ErrorResult("input", e.what());
        }
      }
      if (!r.value("ok", false))
      {
        if (t >= copyTasks)
        {
          r["model"] = job.inputs[t - copyTasks];
          r["reference_readings"] = true;
        }
        else
        {
          r["model"] = job.inputs[t / licensees.size()];
          r["licensee"] = licensees[t % licensees.size()].name;
        }
        failures[t] = r;
      }
      if (t < copyTasks)
        progress.Step(!r.value("ok", false));
    },
    o.cluster);
  progress.Finish();

  // The report: the registry's state of this job's copies (the same after
  // a resumed run as after an uninterrupted one) and the failures.
  json rows = json::array();
  std::string csv = "model,licensee,status,output,output_sha256,strength,unreached_bits,error\n";
  std::string md =
    "# Batch embed: " + job.file + "\n\nMethod " + job.method + ", options " + options +
    (job.target_mrms > 0 ? ", target MRMS " + std::to_string(job.target_mrms) + " %" : "") + "; " +
    std::to_string(job.inputs.size()) + " models x " + std::to_string(licensees.size()) +
    " licensees.\n\n" +
    "| model | licensee | status | output | strength | unreached bits "
    "|\n|---|---|---|---|---|---|\n";
  std::map<std::string, std::size_t> failedModels;
  for (std::size_t m = 0; m < job.inputs.size(); ++m)
    for (std::size_t l = 0; l < licensees.size(); ++l)
    {
      const std::size_t t = m * licensees.size() + l;
      auto f = failures.find(t);
      if (f != failures.end())
      {
        failedModels[job.inputs[m]]++;
        rows.push_back({ { "model", job.inputs[m] },
          { "licensee", licensees[l].name },
          { "status", "failed" },
          { "error", f->second["error"] },
          { "error_kind", f->second["kind"] } });
        csv += Csv(job.inputs[m]) + "," + Csv(licensees[l].name) + ",failed,,,,," +
               Csv(f->second["error"].get<std::string>()) + "\n";
        md += "| " + Md(job.inputs[m]) + " | " + Md(licensees[l].name) +
              " | failed: " + Md(f->second["error"].get<std::string>()) + " | | | |\n";
        continue;
      }
      const auto c = registry.FindCopy(job.inputs[m], licensees[l].name, job.method, options);
      if (!c)
        continue;
      rows.push_back({ { "model", c->model },
        { "licensee", c->licensee },
        { "status", "issued" },
        { "output", c->output },
        { "output_sha256", c->output_sha256 },
        { "strength", c->strength },
        { "unreached_bits", c->unreached_bits },
        { "codeword", c->codeword } });
      csv += Csv(c->model) + "," + Csv(c->licensee) + ",issued," + Csv(c->output) + "," +
             c->output_sha256 + "," + json(c->strength).dump() + "," +
             std::to_string(c->unreached_bits) + ",\n";
      md += "| " + Md(c->model) + " | " + Md(c->licensee) + " | issued | " + Md(c->output) + " | " +
            json(c->strength).dump() + " | " + std::to_string(c->unreached_bits) + " |\n";
    }
  std::size_t minDistance =
    MinimumDistance(job.key, licensees.size() > 0 ? all.size() : 0, payload);
  // The owner's reference readings (blind methods), from the registry.
  json refRows = json::array();
  if (GetMethod(job.method).blind)
  {
    std::size_t registered = 0;
    std::string failedText;
    for (std::size_t m = 0; m < job.inputs.size(); ++m)
    {
      auto f = failures.find(copyTasks + m);
      if (f != failures.end())
      {
        refRows.push_back(
          { { "model", job.inputs[m] }, { "status", "failed" }, { "error", f->second["error"] } });
        failedText += (failedText.empty() ? "" : "; ") + Md(job.inputs[m]) + ": " +
                      Md(f->second["error"].get<std::string>());
      }
      else if (registry.FindReference(job.inputs[m], job.method, options, ""))
      {
        refRows.push_back({ { "model", job.inputs[m] }, { "status", "registered" } });
        ++registered;
      }
    }
    md += "\nReference readings (tracing's thresholds): " + std::to_string(registered) + " of " +
          std::to_string(job.inputs.size()) + " models registered" +
          (failedText.empty() ? "" : "; failed: " + failedText) + ".\n";
  }
  md += "\nCodewords: " + std::to_string(payload) + " payload bits, " + std::to_string(all.size()) +
        " licensees in the registry, minimum Hamming distance " + std::to_string(minDistance) +
        ".\n\nRegistry head after the job: " + registry.Head().Text() +
        " (publish it where nobody else can write: `--expect-head` refuses an older registry).\n";
  json report = { { "job", job.file },
    { "kind", "embed" },
    { "method", job.method },
    { "options", job.options },
    { "registry", job.registry },
    { "registry_head", registry.Head().Text() },
    { "models", job.inputs.size() },
    { "licensees", licensees.size() },
    { "payload_bits", payload },
    { "codeword_min_distance", minDistance },
    { "copies", rows },
    { "reference_readings", refRows } };
  if (job.target_mrms > 0)
    report["target_mrms_percent"] = job.target_mrms;
  const std::string base = Join(job.out, "batch-report");
  WriteReports(base, report, csv, md);

  BatchOutcome out;
  out.failed = failures.size();
  json failedJson = json::array();
  for (const auto& f : failures)
    failedJson.push_back(f.second);
  out.summary = { { "kind", "embed" },
    { "job", job.file },
    { "registry", job.registry },
    { "registry_head", registry.Head().Text() },
    { "copies_total", job.inputs.size() * licensees.size() },
    { "copies_made", made },
    { "copies_already_done", skipped },
    { "copies_failed",
      static_cast<std::size_t>(std::count_if(
        failures.begin(), failures.end(), [&](const auto& f) { return f.first < copyTasks; })) },
    { "reference_readings_made", referencesMade },
    { "reference_readings_already_done", referencesDone },
    { "reference_readings_failed",
      static_cast<std::size_t>(std::count_if(
        failures.begin(), failures.end(), [&](const auto& f) { return f.first >= copyTasks; })) },
    { "workers", workers + ranks - 1 },
    { "ranks", ranks },
    { "payload_bits", payload },
    { "codeword_min_distance", minDistance },
    { "report", base + ".json" },
    { "failures", failedJson } };
  return out;
}

// ------------------------------------------------------------ trace jobs

json CatalogueJson(const TraceCatalogue& c)
{
  return { { "models", c.models },
    { "licensees", LicenseesJson(c.licensees) },
    { "copies", c.copies },
    { "references", c.references },
    { "root", c.root },
    { "key_fingerprint", c.key_fingerprint },
    { "registry", c.registry },
    { "head", c.head } };
}

TraceCatalogue CatalogueFromJson(const json& j)
{
  TraceCatalogue c{ j.at("models").get<std::vector<ModelRow>>(),
    LicenseesFromJson(j.at("licensees")),
    j.at("copies").get<std::vector<CopyRow>>(),
    j.at("references").get<std::vector<ReferenceRow>>(),
    j.at("root").get<std::string>() };
  c.key_fingerprint = j.at("key_fingerprint").get<std::string>();
  c.registry = j.at("registry").get<std::string>();
  c.head = j.at("head").get<std::string>();
  return c;
}

BatchOutcome RunTraceJob(const Job& job, const BatchOptions& o)
{
  RunFiles files;
  DeclareInputFile(job.file, "the job file");
  for (const auto& k : job.key_files)
    DeclareKeyFile(k);
  DeclareInputFile(job.registry, "the registry");
  TraceCatalogue catalogue;
  ShareSetup(o.cluster,
    [&]
    {
      const auto registry = OpenJobRegistry(job, o, false);
      catalogue = TraceCatalogue::From(*registry);
      MakeDirs(job.out);
      return json{ { "catalogue", CatalogueJson(catalogue) } };
    });
  files.ConfineOutputsTo(job.out);
  std::vector<std::size_t> tasks(job.inputs.size());
  for (std::size_t i = 0; i < tasks.size(); ++i)
    tasks[i] = i;
  const int workers = LocalWorkers(o, tasks.size());
  const int ranks = o.cluster ? o.cluster->Size() : 1;
  Progress progress(o.progress, tasks.size(), "suspects");
  std::vector<json> results(tasks.size());
  RunInWorkers(
    tasks,
    workers,
    [&](std::size_t t)
    {
      SetWorkerThreads(workers);
      return TraceOne(job, catalogue, t);
    },
    [&](std::size_t t, const std::string& line)
    {
      json r = ParseJsonBounded(line);
      if (line.empty() || r.is_discarded() || !r.is_object())
        r = ErrorResult("processing", "the worker died on this suspect");
      r["suspect"] = job.inputs[t];
      results[t] = r;
      progress.Step(!r.value("ok", false));
    },
    o.cluster);
  progress.Finish();

  std::size_t accused = 0, failed = 0;
  double sumAccused = 0;
  json rows = json::array();
  std::string csv =
    "suspect,status,model,licensee,false_accusation,best_licensee,best_p_value,error\n";
  std::string md = "# Batch trace: " + job.file + "\n\nFalse-accusation threshold " +
                   json(job.false_accusation).dump() + ", registry " + job.registry + " at head " +
                   catalogue.head + ".\n\n" +
                   "| suspect | model | accused | false-accusation probability | best licensee "
                   "|\n|---|---|---|---|---|\n";
  for (const auto& r : results)
  {
    rows.push_back(r);
    const std::string suspect = r["suspect"];
    if (!r.value("ok", false))
    {
      ++failed;
      csv += Csv(suspect) + ",failed,,,,,," + Csv(r.value("error", "")) + "\n";
      md += "| " + Md(suspect) + " | | failed: " + Md(r.value("error", "")) + " | | |\n";
      continue;
    }
    const bool acc = !r["licensee"].is_null();
    accused += acc ? 1 : 0;
    if (acc)
      sumAccused += r["false_accusation"].get<double>();
    const std::string model = r["model"].is_null() ? "" : r["model"].get<std::string>();
    const std::string who = acc ? r["licensee"].get<std::string>() : "";
    const std::string best =
      r["scores"].empty() ? "" : r["scores"][0]["licensee"].get<std::string>();
    const std::string bestP = r["scores"].empty() ? "" : r["scores"][0]["p_value"].dump();
    csv += Csv(suspect) + "," + (acc ? "accused" : "no licensee") + "," + Csv(model) + "," +
           Csv(who) + "," + r["false_accusation"].dump() + "," + Csv(best) + "," + bestP + ",\n";
    md += "| " + Md(suspect) + " | " + (model.empty() ? "(unknown)" : Md(model)) + " | " +
          (acc ? Md(who) : "no licensee") + " | " + r["false_accusation"].dump() + " | " +
          Md(best) + " |\n";
  }
  const double expected = static_cast<double>(job.inputs.size()) * job.false_accusation;
  md += "\nExpected number of false accusations over these " + std::to_string(job.inputs.size()) +
        " suspects: at most M x threshold = " + json(expected).dump() +
        " (each suspect's probability of accusing any innocent is at most the threshold).\n";
  json report = { { "job", job.file },
    { "kind", "trace" },
    { "registry", job.registry },
    { "registry_head", catalogue.head },
    { "false_accusation_threshold", job.false_accusation },
    { "suspects", rows },
    { "expected_false_accusations_bound", expected } };
  const std::string base = Join(job.out, "trace-report");
  WriteReports(base, report, csv, md);
  BatchOutcome out;
  out.failed = failed;
  out.summary = { { "kind", "trace" },
    { "job", job.file },
    { "registry", job.registry },
    { "registry_head", catalogue.head },
    { "suspects", job.inputs.size() },
    { "accused", accused },
    { "no_licensee", job.inputs.size() - accused - failed },
    { "failed", failed },
    { "expected_false_accusations_bound", expected },
    { "accused_false_accusation_sum", sumAccused },
    { "workers", workers + ranks - 1 },
    { "ranks", ranks },
    { "report", base + ".json" } };
  return out;
}
} // namespace

std::string CopyPath(const std::string& out,
  const std::string& model,
  const std::string& licensee,
  const std::string& ext)
{
  return Join(out, model) + "/" + licensee + ext;
}

namespace
{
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
    EmbedWorker worker{ *job, licensees, PayloadBits(*job) };
    o.cluster->Serve(
      [&](std::size_t t)
      {
        SetWorkerThreads(perMachine);
        return JsonText(worker.Run(t));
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
