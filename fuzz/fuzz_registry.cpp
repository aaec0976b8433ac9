// SPDX-License-Identifier: GPL-3.0-or-later
// A registry file handed to MeshMark (batch/registry.h): any bytes, as an
// SQLite file with any schema. Opening it for reading, listing it and
// trying to upgrade it may refuse it (RegistryError), never crash, hang or
// write anything but the upgrade's own new file; an accepted registry
// authenticates under the fuzzer's key.
#include "fuzz_common.h"
#include "registry.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const std::string dir = []
  {
    char t[] = "/tmp/fuzz-registry-XXXXXX";
    return std::string(::mkdtemp(t));
  }();
  const std::string file = dir + "/r.sqlite";
  for (const char* f : { "/r.sqlite",
         "/r.sqlite.v1.bak",
         "/r.sqlite.v2.bak",
         "/r.sqlite.v3.bak",
         "/r.sqlite-journal" })
    ::unlink((dir + f).c_str());
  {
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const std::string key = "fuzz registry key";
  try
  {
    meshmark::Registry r(file, key, false);
    (void)r.Export();
    (void)r.Head().Text();
  }
  catch (const meshmark::RegistryError&)
  {
  }
  catch (const meshmark::RegistryWriteError&)
  {
  }
  try
  {
    const meshmark::UpgradeReport u = meshmark::Registry::Upgrade(file, key);
    // An upgraded registry opens and authenticates.
    meshmark::Registry r(file, key, false);
    if (r.Head().seq < 2)
      std::abort();
    (void)u;
  }
  catch (const meshmark::RegistryError&)
  {
  }
  catch (const meshmark::RegistryWriteError&)
  {
  }
  return 0;
}
