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

// The keys of a trace: every --key-file (the registry's and those that
// issued copies before a rotation), else --key or MESHMARK_KEY.
std::vector<std::string> TraceKeys(const CatalogueOptions& c)
{
  std::vector<std::string> keys;
  for (const auto& f : c.keyFiles)
    keys.push_back(ResolveKey(f, ""));
  if (keys.empty())
    keys.push_back(ResolveKey("", c.key));
  return keys;
}

// The key among keys whose fingerprint the registry names (the first if none).
std::string RegistryKey(const std::string& file, const std::vector<std::string>& keys)
{
  if (keys.size() == 1)
    return keys.front();
  try
  {
    const std::string stored = Registry::StoredKeyFingerprint(file);
    for (const auto& k : keys)
      if (MacEqual(KeyFingerprint(k), stored))
        return k;
  }
  catch (const RegistryError& e)
  {
    throw CliError(kExitInput, e.what());
  }
  return keys.front();
}

// A shell word for the reproduction command.
std::string ShellWord(const std::string& s)
{
  std::string q = "'";
  for (char ch : s)
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

void WriteEvidence(const CatalogueOptions& c,
  const TraceResult& r,
  const TraceCatalogue& catalogue,
  double fa)
{
  std::string dir = c.evidence;
  while (dir.size() > 1 && dir.back() == '/')
    dir.pop_back();
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0 && ::mkdir(dir.c_str(), 0777) != 0)
    throw OutputError("cannot create the evidence folder " + dir + ": " + std::strerror(errno));
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw CliError(kExitUsage, "--evidence " + dir + " is not a folder");
  std::string command =
    "meshmark trace -i " + ShellWord(c.input) + " --registry " + ShellWord(c.registryFile);
  for (const auto& f : c.keyFiles)
    command += " --key-file " + ShellWord(f);
  if (c.keyFiles.empty())
    command += " --key-file KEY";
  command += " --expect-head " + catalogue.head + " --false-accusation " +
             nlohmann::json(fa).dump() + " --json";
  json e = r.EvidenceJson(catalogue);
  e["reproduce"] = command;
  e["false_accusation_threshold"] = fa;
  e["version"] = MESHMARK_VERSION;
  std::string md = "# Trace evidence\n\nSuspect: `" + c.input + "`, sha256 `" + r.suspect_sha256 +
                   "`.\n\nRegistry: `" + c.registryFile + "` at head `" + catalogue.head +
                   "` (sequence number and digest of its last commit; compare it with the head "
                   "the owner published).\n\n";
  if (r.licensee)
    md += "Accused: **" + *r.licensee + "**, with a false-accusation probability of " +
          nlohmann::json(r.false_accusation).dump() + " (at most " + nlohmann::json(fa).dump() +
          "): the union bound over " + std::to_string(r.hypotheses) +
          " hypotheses (configuration, licensee, reading), each licensee's best p-value times "
          "that count.\n\n";
  else
    md += "Nobody accused: the best false-accusation probability is " +
          nlohmann::json(r.false_accusation).dump() + " over " + std::to_string(r.hypotheses) +
          " hypotheses, above the threshold " + nlohmann::json(fa).dump() + ".\n\n";
  md += "`evidence.json` holds every score (p-value, agreeing bits), each reading's soft values "
        "(one per raw bit, positive reads 1), the record each private reading used and its "
        "sha256, and the registry's rows they rest on (the licensees' codewords, the model's "
        "reference readings). With the key, this command reproduces the reading:\n\n    " +
        command + "\n";
  WriteFileAtomically(dir + "/evidence.json", JsonText(e, 2) + "\n");
  WriteFileAtomically(dir + "/README.md", md);
}

int CmdTrace(const CatalogueOptions& c)
{
  const std::string expect = ExpectedHead(c.expectHead);
  DeclareInputFile(c.input, "the suspect");
  for (const auto& f : c.keyFiles)
    DeclareKeyFile(f);
  if (!c.evidence.empty())
  {
    CheckOutputFile(c.evidence + "/evidence.json", "the evidence");
    CheckOutputFile(c.evidence + "/README.md", "the evidence");
  }
  const std::vector<std::string> keys = TraceKeys(c);
  const auto reg = OpenRegistry(c.registryFile, RegistryKey(c.registryFile, keys));
  if (!expect.empty())
  {
    try
    {
      reg->CheckDescendsFrom(RegistryHead::Parse(expect));
    }
    catch (const RegistryError& e)
    {
      throw CliError(kExitInput, e.what());
    }
  }
  double fa = kDefaultFalseAccusation;
  if (!c.falseAccusation.empty())
  {
    fa = ParseNumber(c.falseAccusation);
    if (!(fa > 0 && fa < 1))
      throw CliError(kExitUsage, "--false-accusation must be in (0, 1)");
  }
  const TraceCatalogue catalogue = TraceCatalogue::From(*reg);
  TraceResult r;
  try
  {
    r = TraceSuspect(c.input, catalogue, keys, fa, c.candidates);
  }
  catch (const RunError& e)
  {
    throw CliError(e.kind == RunError::Input ? kExitInput : kExitFailure, e.what());
  }
  catch (const PipelineError& e)
  {
    throw CliError(kExitFailure, e.what());
  }
  if (!c.evidence.empty())
    WriteEvidence(c, r, catalogue, fa);
  if (c.json)
  {
    json j = r.ToJson();
    if (!c.evidence.empty())
      j["evidence"] = c.evidence;
    PrintJson(j);
    return kExitOk;
  }
  std::cout << "model:    " << (r.model ? *r.model : "(not identified)") << "\n";
  if (r.licensee)
    std::cout << "licensee: " << *r.licensee << " (false-accusation probability "
              << r.false_accusation << " <= " << fa << ")\n";
  else
    std::cout << "licensee: none accused (best: "
              << (r.scores.empty() ? "none" : r.scores.front().licensee)
              << ", false-accusation probability " << r.false_accusation << " > " << fa << ")\n";
  for (const auto& s : r.scores)
    std::cout << "  " << s.licensee << ": " << s.agreeing_bits << " of " << s.bits
              << " bits agree, p " << s.p_value << " (" << s.method
              << (s.references ? ", the model's reference thresholds" : "") << ")\n";
  for (const auto& s : r.skipped)
    std::cout << "  not tried: " << s << "\n";
  std::cout << "registry: " << c.registryFile << " at head " << catalogue.head << "\n";
  if (!c.evidence.empty())
    std::cout << "evidence: " << c.evidence << (c.evidence.back() == '/' ? "" : "/")
              << "evidence.json\n";
  return kExitOk;
}

class TraceCommand : public cli::Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("trace",
      "trace a suspect copy to the licensee it was issued to, with the probability of accusing an "
      "innocent");
    Sub->add_option("-i,--input", c.input, "the suspect mesh")->required();
    Sub->add_option("--registry", c.registryFile, "the registry (SQLite)")->required();
    Sub->add_option("--key-file",
      c.keyFiles,
      "the key file (repeatable: the registry's key, and the keys that issued copies before a "
      "rotation)");
    Sub->add_option("--key", c.key, "the key (visible to other users: prefer --key-file)");
    Sub->add_option("--false-accusation",
      c.falseAccusation,
      "accuse only when the probability that an innocent scores as well is at most this (default "
      "1e-6)");
    Sub->add_option("--expect-head",
      c.expectHead,
      "refuse a registry whose history does not hold this head (SEQ:DIGEST, as `registry head` "
      "printed it)");
    Sub->add_option("--evidence",
      c.evidence,
      "write what the accusation rests on to this folder: evidence.json (the suspect's sha256, the "
      "registry's head and rows used, the readings, every hypothesis) and README.md");
    Sub
      ->add_option("--candidates",
        c.candidates,
        "models whose records a private method's trace may read, nearest shapes first, until "
        "one accuses (default 8; each one's licensees count as hypotheses)")
      ->check(CLI::Range(std::size_t{ 1 }, std::size_t{ 1000000 }));
    Sub->add_flag("--json", c.json, "print one JSON object on stdout");
    Sub->add_flag("-q,--quiet", c.quiet, "no progress output");
  }
  int Run() override { return CmdTrace(c); }
  bool ReadsMeshes() const override { return true; }

private:
  CatalogueOptions c;
};
} // namespace

namespace cli
{
std::unique_ptr<Command> MakeTraceCommand()
{
  return std::make_unique<TraceCommand>();
}
} // namespace cli
} // namespace meshmark
