// SPDX-License-Identifier: GPL-3.0-or-later
#include "cmd_catalogue.h"

#include "batch.h"
#include "batch_mpi.h"
#include "cli_support.h"
#include "crypto/keyed_prf.h"
#include "crypto/licensee_codes.h"
#include "description/param_description.h"
#include "formats/file_policy.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "licensee_names.h"
#include "mesh/mesh_types.h"
#include "pipeline.h"
#include "registry.h"
#include "trace.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <sys/stat.h>

namespace meshmark
{
std::unique_ptr<Registry> OpenRegistry(const std::string& file, const std::string& key)
{
  if (file.empty())
    throw CliError(kExitUsage, "give --registry FILE");
  DeclareInputFile(file, "the registry");
  try
  {
    auto r = std::make_unique<Registry>(file, key, false);
    for (const auto& w : r->Warnings())
      std::cerr << "meshmark: warning: registry " << file << ": " << w << "\n";
    return r;
  }
  catch (const RegistryError& e)
  {
    throw CliError(kExitInput, e.what());
  }
}

std::string ExpectedHead(const std::string& text)
{
  if (text.empty())
    return text;
  try
  {
    RegistryHead::Parse(text);
  }
  catch (const std::invalid_argument& e)
  {
    throw CliError(kExitUsage, std::string("--expect-head: ") + e.what());
  }
  return text;
}
} // namespace meshmark
