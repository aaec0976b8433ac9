// SPDX-License-Identifier: GPL-3.0-or-later
// A job file read and checked, and the paths of a job's files.
#include "batch_detail.h"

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

#include "vtkMeshMarkReader.h"
#include "vtkMeshMarkWriter.h"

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
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace meshmark
{
namespace batch_detail
{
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

// Creates dir and the folders above it that are missing. With a root (an
// existing folder above dir), every folder from the root down must stay
// within the root's real path: a link in the output tree that leads out
// of it is refused (FilePolicyError) before anything is created there.
void MakeDirs(const std::string& dir, const std::string& root)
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
  bool gz = false;
  const std::string f = vtkMeshMarkReader::FormatOf(name, &gz);
  return f.empty() ? "" : "." + f + (gz ? ".gz" : "");
}

std::string Quoted(const std::string& s)
{
  return JsonText(json(s));
}

bool IsFolder(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

std::size_t PayloadBits(const Job& job)
{
  const std::size_t bits = std::stoul(job.options["bits"].get<std::string>());
  return job.options["ecc"] == "true" ? EccPayloadBits(bits) : bits;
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

namespace
{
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

std::vector<std::string> ExpandInputs(const Job& job, std::vector<std::string>& not_models)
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
      {
        // A glob of a catalogue folder also matches the models' companions
        // (an OBJ's .mtl, its textures): they are not models. A file named
        // as such must be one.
        if (rel.find_first_of("*?[") != std::string::npos)
        {
          not_models.push_back(name);
          continue;
        }
        throw JobError("job file: " + name + ": not a mesh file (accepted: " +
                       vtkMeshMarkReader::SupportedExtensions() + ")");
      }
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

} // namespace

namespace
{
// The job file's JSON object, its keys checked against the known ones and
// the required ones there.
json ReadJobJson(const std::string& file)
{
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
    "candidates",
    "description" };
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key()))
      throw JobError("job file: unknown key \"" + it.key() + "\"");
  for (const char* k : { "kind", "inputs", "out", "key_file" })
    if (!j.contains(k))
      throw JobError(std::string("job file: \"") + k + "\" is required");
  return j;
}

// What both kinds of job have: kind, inputs, out, key files, registry.
void ReadCommon(const json& j, Job& job)
{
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
}

// An embed job's licensees: each name checked, none twice.
void ReadLicensees(const json& j, Job& job)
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
}

// An embed job's method and options (merge_points and target_mrms with them).
void ReadMethod(const json& j, Job& job)
{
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
}

// An embed job's output format: "same" or an extension the writer knows.
void ReadFormat(const json& j, Job& job)
{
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
}

// Enough payload bits for the licensees' codewords.
void CheckCapacity(Job& job)
{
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

// A trace job: nothing of an embed job's, and its false-accusation bound.
void ReadTrace(const json& j, Job& job)
{
  for (const char* k :
    { "licensees", "method", "options", "target_mrms", "format", "merge_points" })
    if (j.contains(k))
      throw JobError(std::string("job file: \"") + k + "\" belongs to an embed job");
  if (j.contains("candidates"))
  {
    const double c = Get<double>(j, "candidates", "a number of models");
    if (!(c >= 1 && c <= 1000000) || c != std::floor(c))
      throw JobError("job file: \"candidates\" must be a whole number in [1, 1000000]");
    job.candidates = static_cast<std::size_t>(c);
  }
  if (j.contains("false_accusation"))
  {
    job.false_accusation = Get<double>(j, "false_accusation", "a probability");
    if (!(job.false_accusation > 0 && job.false_accusation < 1))
      throw JobError("job file: \"false_accusation\" must be in (0, 1)");
  }
}
} // namespace

Job ParseJob(const std::string& file)
{
  Job job;
  job.file = file;
  job.dir = Dirname(file);
  const json j = ReadJobJson(file);
  ReadCommon(j, job);
  if (job.kind == "embed")
  {
    ReadLicensees(j, job);
    ReadMethod(j, job);
    ReadFormat(j, job);
    CheckCapacity(job);
  }
  else
    ReadTrace(j, job);
  job.inputs = ExpandInputs(job, job.not_models);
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
} // namespace batch_detail

using batch_detail::Absolute;
using batch_detail::Join;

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

std::string CopyPath(const std::string& out,
  const std::string& model,
  const std::string& licensee,
  const std::string& ext)
{
  return Join(out, model) + "/" + licensee + ext;
}
} // namespace meshmark
