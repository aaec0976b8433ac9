// SPDX-License-Identifier: GPL-3.0-or-later
#include "crypto/stage_key.h"

#include "formats/file_policy.h"
#include "formats/mesh_formats.h"

#include <cstdlib>
#include <stdexcept>

namespace meshmark
{
std::string ReadKeyFile(const std::string& path)
{
  std::string key;
  DeclareKeyFile(path);
  try
  {
    key = ReadFileBytes(path, kMaxKeyFileBytes);
  }
  catch (const InputError& e)
  {
    throw InputError(std::string("key file ") + e.what());
  }
  if (!key.empty() && key.back() == '\n')
  {
    key.pop_back();
    if (!key.empty() && key.back() == '\r')
      key.pop_back();
  }
  if (key.empty())
    throw InputError("key file " + path + " is empty");
  return key;
}

bool StageKeyAvailable(const std::string& bytes, const std::string& file)
{
  const char* env = std::getenv("MESHMARK_KEY");
  return !bytes.empty() || !file.empty() || (env && *env);
}

std::string ResolveStageKey(const std::string& bytes, const std::string& file)
{
  if (!bytes.empty())
    return bytes;
  if (!file.empty())
    return ReadKeyFile(file);
  if (const char* env = std::getenv("MESHMARK_KEY"))
    if (*env)
      return env;
  throw std::invalid_argument(
    "no key: set a key file (the file's bytes are the key) or MESHMARK_KEY");
}
} // namespace meshmark
