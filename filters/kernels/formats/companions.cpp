// SPDX-License-Identifier: GPL-3.0-or-later
// The files a model names beside itself (companions.h).
#include "formats/companions.h"

#include "formats/file_policy.h"
#include "formats/gltf.h"
#include "formats/mesh_formats.h"
#include "formats/mesh_readers.h"
#include "formats/safe_output.h"

#include <cerrno>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace meshmark
{
namespace
{
bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

} // namespace

// '\\' is read as '/': OBJ files from Windows write ".\\wood.jpg", and
// viewers follow it.
std::string CompanionRelativeName(std::string n)
{
  for (char& c : n)
    if (c == '\\')
      c = '/';
  if (n.empty() || n.front() == '/' || n.find('\0') != std::string::npos ||
      (n.size() >= 2 && n[1] == ':'))
    return "";
  std::string out;
  std::size_t b = 0;
  while (b <= n.size())
  {
    const std::size_t e = std::min(n.find('/', b), n.size());
    const std::string part = n.substr(b, e - b);
    if (part == "..")
      return "";
    if (!part.empty() && part != ".")
      out += (out.empty() ? "" : "/") + part;
    b = e + 1;
  }
  return out;
}

namespace
{
// The bytes of the companion `rel` of a model in `dir`, through the input
// policy (a regular file inside the model's folder); false, with why, when
// it is missing or refused.
bool ReadCompanion(const std::string& dir,
  const std::string& rel,
  std::string& bytes,
  std::string& why)
{
  if (rel.empty())
  {
    why = "not a relative name inside the model's folder";
    return false;
  }
  const std::string path = dir + "/" + rel;
  struct stat st;
  if (stat(path.c_str(), &st) != 0)
  {
    why = "missing";
    return false;
  }
  try
  {
    CheckInputFile(path, dir, "the companion file " + rel, false);
    bytes = ReadFileBytes(path, kMaxCompanionBytes);
  }
  catch (const std::exception& e)
  {
    why = e.what();
    return false;
  }
  return true;
}
} // namespace

std::vector<Companion> ModelCompanions(const std::string& model)
{
  std::vector<Companion> out;
  bool gz = false;
  std::string lower = model;
  for (char& c : lower)
    c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (EndsWith(lower, ".gz"))
  {
    gz = true;
    lower.resize(lower.size() - 3);
  }
  const bool obj = EndsWith(lower, ".obj"),
             gltf = EndsWith(lower, ".gltf") || EndsWith(lower, ".glb");
  if (!obj && !gltf)
    return out;
  const std::string dir = ParentFolder(model);
  std::string bytes = ReadFileBytes(model);
  if (gz)
    bytes = Gunzip(bytes, model);
  auto add = [&](const std::string& written)
  {
    const std::string rel = CompanionRelativeName(written);
    for (const auto& c : out)
      if (c.name == (rel.empty() ? written : rel))
        return static_cast<Companion*>(nullptr);
    out.push_back({ rel.empty() ? written : rel, "", "", "" });
    Companion& c = out.back();
    if (!ReadCompanion(dir, rel, c.bytes, c.problem))
      c.bytes.clear();
    return &c;
  };
  if (gltf)
  {
    for (const std::string& name : GltfCompanionNames(bytes, model))
      add(name);
    return out;
  }
  for (const std::string& lib : ObjMaterialLibraries(bytes))
  {
    Companion* c = add(lib);
    if (!c || !c->problem.empty())
      continue;
    // A texture is named relative to the library's own folder.
    const std::string libDir = ParentFolder(lib);
    const std::string mtl = c->bytes;
    for (const std::string& tex : MtlTextureFiles(mtl))
      add(libDir == "." ? tex : libDir + "/" + tex);
  }
  return out;
}

std::vector<Companion> CopyCompanions(const std::string& model, const std::string& copy)
{
  std::vector<Companion> found = ModelCompanions(model);
  const std::string dir = ParentFolder(copy);
  for (Companion& c : found)
  {
    if (!c.problem.empty())
      continue;
    const std::string dest = dir + "/" + c.name;
    if (SameFile(dest, ParentFolder(model) + "/" + c.name))
    {
      c.status = "in place";
      continue;
    }
    struct stat st;
    if (stat(dest.c_str(), &st) == 0)
    {
      std::string there;
      try
      {
        there = ReadFileBytes(dest, kMaxCompanionBytes);
      }
      catch (const std::exception&)
      {
      }
      if (there == c.bytes)
        c.status = "in place";
      else
        c.problem = "a different file of that name is already beside the copy (not replaced)";
      continue;
    }
    // Folders the name holds ("textures/wood.png"), inside the copy's.
    for (std::size_t s = c.name.find('/'); s != std::string::npos; s = c.name.find('/', s + 1))
    {
      const std::string sub = dir + "/" + c.name.substr(0, s);
      if (mkdir(sub.c_str(), 0777) != 0 && errno != EEXIST)
        throw OutputError(sub + ": cannot make the folder");
    }
    WriteFileAtomically(dest, c.bytes);
    c.status = "copied";
  }
  return found;
}
} // namespace meshmark
