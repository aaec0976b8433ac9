// SPDX-License-Identifier: GPL-3.0-or-later
#include "cmd_catalogue.h"
#include "command.h"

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
namespace
{
using nlohmann::json;
using namespace cli;

int CmdRegistry(const CatalogueOptions& c)
{
  if (*c.upgrade)
  {
    const std::string key = ResolveKey(c.keyFile, c.key);
    UpgradeReport u;
    try
    {
      u = Registry::Upgrade(c.registryFile, key);
    }
    catch (const RegistryError& e)
    {
      throw CliError(kExitInput, e.what());
    }
    if (c.json)
      PrintJson({ { "registry", c.registryFile },
        { "from_version", u.from_version },
        { "to_version", Registry::kSchemaVersion },
        { "rows", u.rows },
        { "verified", u.verified },
        { "backup", u.backup },
        { "head", u.head.Text() },
        { "report", u.text } });
    else
      std::cout << "upgraded " << c.registryFile << " from version " << u.from_version << " to "
                << Registry::kSchemaVersion << ": " << u.text << "; the old file is kept as "
                << u.backup << "; head " << u.head.Text() << "\n";
    if (!u.verified)
      std::cerr << "meshmark: warning: " << c.registryFile << ": " << u.text << "\n";
    return kExitOk;
  }
  if (*c.rotate)
  {
    const std::string oldKey = ResolveKey(c.keyFile, c.key);
    const std::string newKey = ResolveKey(c.newKeyFile, "");
    RegistryHead h;
    try
    {
      h = Registry::Rotate(c.registryFile, oldKey, newKey);
    }
    catch (const RegistryError& e)
    {
      throw CliError(kExitInput, e.what());
    }
    if (c.json)
      PrintJson({ { "registry", c.registryFile },
        { "key_fingerprint", KeyFingerprint(newKey) },
        { "previous_key_fingerprint", KeyFingerprint(oldKey) },
        { "head", h.Text() } });
    else
      std::cout << "rotated " << c.registryFile << " to the key " << KeyFingerprint(newKey)
                << " (was " << KeyFingerprint(oldKey) << "); new head " << h.Text()
                << ": publish it. Copies issued before keep the old key: trace them with both "
                   "--key-file\n";
    return kExitOk;
  }
  if (!c.keyFile.empty())
    DeclareKeyFile(c.keyFile);
  const std::string key = ResolveKey(c.keyFile, c.key);
  const auto reg = OpenRegistry(c.registryFile, key);
  if (*c.head)
  {
    const RegistryHead h = reg->Head();
    if (c.json)
      PrintJson({ { "registry", c.registryFile },
        { "head", h.Text() },
        { "seq", h.seq },
        { "digest", h.digest } });
    else
      std::cout << h.Text() << "\n";
    return kExitOk;
  }
  const json all = reg->Export();
  if (*c.exportCmd)
  {
    if (c.out.empty() || c.out == "-")
      std::cout << JsonText(all, 2) << "\n";
    else
    {
      CheckOutputFile(c.out, "--output");
      WriteFileAtomically(c.out, JsonText(all, 2) + "\n");
    }
    return kExitOk;
  }
  if (*c.list)
  {
    if (c.json)
    {
      json j = { { "models", json::array() },
        { "licensees", json::array() },
        { "copies", all["copies"].size() },
        { "reference_readings", all["reference_readings"].size() },
        { "head", reg->Head().Text() } };
      for (const auto& m : all["models"])
        j["models"].push_back(m["name"]);
      for (const auto& l : all["licensees"])
        j["licensees"].push_back(l["name"]);
      PrintJson(j);
      return kExitOk;
    }
    std::cout << all["models"].size() << " models, " << all["licensees"].size() << " licensees, "
              << all["copies"].size() << " copies issued, " << all["reference_readings"].size()
              << " reference readings; head " << reg->Head().Text() << "\nmodels:\n";
    for (const auto& m : all["models"])
      std::cout << "  " << m["name"].get<std::string>() << "  (" << m["vertices"]
                << " vertices, sha256 " << m["sha256"].get<std::string>().substr(0, 16) << "...)\n";
    std::cout << "licensees:\n";
    for (const auto& l : all["licensees"])
      std::cout << "  " << l["name"].get<std::string>() << "\n";
    return kExitOk;
  }
  // show NAME: a model's or a licensee's copies (licensee names compared
  // under the name rule).
  auto folded = [](const std::string& n)
  {
    try
    {
      return FoldLicenseeName(n);
    }
    catch (const std::invalid_argument&)
    {
      return n;
    }
  };
  const std::string wanted = folded(c.name);
  json copies = json::array();
  bool known = false;
  for (const auto& m : all["models"])
    known = known || m["name"] == c.name;
  for (const auto& l : all["licensees"])
    known = known || folded(l["name"].get<std::string>()) == wanted;
  if (!known)
    throw CliError(
      kExitUsage, "no model or licensee named " + JsonText(json(c.name)) + " in the registry");
  for (const auto& cp : all["copies"])
    if (cp["model"] == c.name || folded(cp["licensee"].get<std::string>()) == wanted)
      copies.push_back(cp);
  if (c.json)
    PrintJson({ { "name", c.name }, { "copies", copies } });
  else
    for (const auto& cp : copies)
      std::cout << cp["model"].get<std::string>() << " -> " << cp["licensee"].get<std::string>()
                << ": " << cp["output"].get<std::string>() << " ("
                << cp["method"].get<std::string>() << ", strength " << cp["strength"]
                << ", codeword " << cp["codeword"].get<std::string>() << ")\n";
  return kExitOk;
}

class RegistryCommand : public cli::Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand(
      "registry", "read the licensee registry; print its head; upgrade or rotate its key");
    Sub->require_subcommand(1);
    c.list = Sub->add_subcommand("list", "the models and licensees");
    c.show = Sub->add_subcommand("show", "the copies of a model or of a licensee");
    c.show->add_option("name", c.name, "a model or licensee name")->required();
    c.exportCmd = Sub->add_subcommand("export", "every table, as JSON, in key order");
    c.exportCmd->add_option("-o,--output", c.out, "write it to this file (default: stdout)");
    c.head = Sub->add_subcommand("head",
      "print the registry's head, SEQ:DIGEST (its last commit's number and digest): publish it "
      "where nobody else can write, and give it to --expect-head to refuse an older file");
    c.upgrade = Sub->add_subcommand("upgrade",
      "rewrite a registry of an older schema (1 to 3) as the current one, after checking what can "
      "be checked (row MACs and digest; version 1 has none, and the report says so)");
    c.upgrade->add_option("registry", c.registryFile, "the registry (SQLite)")->required();
    c.rotate = Sub->add_subcommand("rotate",
      "sign the registry under a new key: new copies under the new key, copies issued under the "
      "old one still traced (give trace both key files)");
    c.rotate->add_option("--new-key-file", c.newKeyFile, "the new key file")->required();
    for (CLI::App* s : { c.list, c.show, c.exportCmd, c.head, c.upgrade, c.rotate })
    {
      if (s != c.upgrade)
        s->add_option("--registry", c.registryFile, "the registry (SQLite)")->required();
      s->add_option("--key-file",
        c.keyFile,
        s == c.rotate ? "the registry's key file (the old key)" : "the key file");
      s->add_option("--key", c.key, "the key (visible to other users: prefer --key-file)");
      if (s != c.exportCmd)
        s->add_flag("--json", c.json, "print one JSON object on stdout");
    }
  }
  int Run() override { return CmdRegistry(c); }

private:
  CatalogueOptions c;
};
} // namespace

namespace cli
{
std::unique_ptr<Command> MakeRegistryCommand()
{
  return std::make_unique<RegistryCommand>();
}
} // namespace cli
} // namespace meshmark
