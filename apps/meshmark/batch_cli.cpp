// SPDX-License-Identifier: GPL-3.0-or-later
#include "batch_cli.h"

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

#include <cerrno>
#include <cstring>
#include <iostream>
#include <sys/stat.h>

namespace meshmark
{
namespace
{
using nlohmann::json;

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

// --expect-head's text, checked before any work.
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

int CmdBatch(const CatalogueCommands& c)
{
  BatchOptions o;
  o.jobs = c.jobs;
  o.progress = !c.quiet;
  o.expect_head = ExpectedHead(c.expectHead);
  // Under mpirun: rank 0 schedules and reports, the others serve it (the
  // cluster's end releases them and finalises MPI, errors included).
  std::unique_ptr<Cluster> cluster;
  try
  {
    cluster = StartCluster();
  }
  catch (const std::runtime_error& e)
  {
    throw CliError(kExitUsage, e.what());
  }
  o.cluster = cluster.get();
  if (cluster && cluster->Rank() != 0)
    o.progress = false;
  BatchOutcome r;
  try
  {
    r = RunBatchJob(c.job, o);
  }
  catch (const JobError& e)
  {
    throw CliError(kExitUsage, e.what());
  }
  catch (const InputError& e)
  {
    throw CliError(kExitInput, e.what());
  }
  catch (const RegistryError& e)
  {
    throw CliError(kExitInput, e.what());
  }
  if (cluster && cluster->Rank() != 0)
    return kExitOk; // rank 0 reports
  if (c.json)
    PrintJson(r.summary);
  else if (r.summary["kind"] == "embed")
    std::cout << "batch embed: " << r.summary["copies_made"] << " copies made, "
              << r.summary["copies_already_done"] << " already done, " << r.summary["copies_failed"]
              << " failed (" << r.summary["workers"] << " workers); registry "
              << r.summary["registry"].get<std::string>() << " at head "
              << r.summary["registry_head"].get<std::string>() << ", report "
              << r.summary["report"].get<std::string>() << "\n";
  else
    std::cout << "batch trace: " << r.summary["suspects"] << " suspects, " << r.summary["accused"]
              << " accused, " << r.summary["no_licensee"] << " with no licensee, "
              << r.summary["failed"] << " failed; expected false accusations at most "
              << r.summary["expected_false_accusations_bound"] << "; registry head "
              << r.summary["registry_head"].get<std::string>() << "; report "
              << r.summary["report"].get<std::string>() << "\n";
  if (r.failed > 0)
  {
    for (const auto& f : r.summary.value("failures", json::array()))
      std::cerr << "meshmark: batch: " << f.value("model", "") << " for " << f.value("licensee", "")
                << ": " << f.value("error", "") << "\n";
    return kExitPartial;
  }
  return kExitOk;
}

// The keys of a trace: every --key-file (the registry's and those that
// issued copies before a rotation), else --key or MESHMARK_KEY.
std::vector<std::string> TraceKeys(const CatalogueCommands& c)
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

void WriteEvidence(const CatalogueCommands& c,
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

int CmdTrace(const CatalogueCommands& c)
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
    r = TraceSuspect(c.input, catalogue, keys, fa);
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

int CmdRegistry(const CatalogueCommands& c)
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
} // namespace

void AddCatalogueCommands(CLI::App& app, CatalogueCommands& c)
{
  c.batch = app.add_subcommand("batch",
    "run a job file: mark a catalogue for many licensees (kind embed), or trace a folder of "
    "suspects (kind trace); resumable, in parallel workers; exit 5 when some files failed");
  c.batch->add_option("job", c.job, "the job file (JSON; docs/batch.md)")->required();
  c.batch->add_option("--jobs", c.jobs, "worker processes (default: one per core)")
    ->check(CLI::Range(0, 1024));
  c.batch->add_flag("--json", c.json, "print a JSON summary on stdout");
  c.batch->add_flag("-q,--quiet", c.quiet, "no progress bar");
  c.batch->add_option("--expect-head",
    c.expectHead,
    "refuse a registry whose history does not hold this head (SEQ:DIGEST, as `registry head` "
    "printed it): an older copy of the file put back");

  c.trace = app.add_subcommand("trace",
    "trace a suspect copy to the licensee it was issued to, with the probability of accusing an "
    "innocent");
  c.trace->add_option("-i,--input", c.input, "the suspect mesh")->required();
  c.trace->add_option("--registry", c.registryFile, "the registry (SQLite)")->required();
  c.trace->add_option("--key-file",
    c.keyFiles,
    "the key file (repeatable: the registry's key, and the keys that issued copies before a "
    "rotation)");
  c.trace->add_option("--key", c.key, "the key (visible to other users: prefer --key-file)");
  c.trace->add_option("--false-accusation",
    c.falseAccusation,
    "accuse only when the probability that an innocent scores as well is at most this (default "
    "1e-6)");
  c.trace->add_option("--expect-head",
    c.expectHead,
    "refuse a registry whose history does not hold this head (SEQ:DIGEST, as `registry head` "
    "printed it)");
  c.trace->add_option("--evidence",
    c.evidence,
    "write what the accusation rests on to this folder: evidence.json (the suspect's sha256, the "
    "registry's head and rows used, the readings, every hypothesis) and README.md");
  c.trace->add_flag("--json", c.json, "print one JSON object on stdout");
  c.trace->add_flag("-q,--quiet", c.quiet, "no progress output");

  c.traceTrials = app.add_subcommand("trace-trials",
    "validate tracing: suspects marked for nobody, for one licensee or averaged from two, after "
    "the protocol attacks; measures the false-accusation rates against the bound");
  c.traceTrials->add_option("--method", c.trials.method, "a blind method")->required();
  c.traceTrials->add_option("--trials", c.trials.trials, "trials (default 3000)")
    ->check(CLI::Range(1, 100000000));
  c.traceTrials->add_option("--mesh-dir", c.trials.mesh_dir, "folder of meshes")->required();
  c.traceTrials->add_option("--meshes", c.trials.meshes, "only these meshes of --mesh-dir");
  c.traceTrials->add_option("--licensees", c.trials.licensees, "licensees (default 50)")
    ->check(CLI::Range(3, 4096));
  c.traceTrials->add_option("--bits", c.trials.bits, "payload bits (default 64)")
    ->check(CLI::Range(8, 4096));
  c.traceTrials->add_option("--seed", c.trials.seed, "seed of the trials (default 1)");
  c.traceTrials->add_option("--jobs", c.trials.jobs, "parallel jobs (default: one per core)")
    ->check(CLI::Range(0, 256));
  c.traceTrials->add_option("--out", c.trials.out, "report folder")->required();
  c.traceTrials->add_flag("-q,--quiet", c.trials.quiet, "no progress output");
  c.traceTrials->add_flag("--blind-thresholds",
    c.trials.blind_thresholds,
    "score the soft values against the threshold 0, without the reference readings");

  c.registry = app.add_subcommand(
    "registry", "read the licensee registry; print its head; upgrade or rotate its key");
  c.registry->require_subcommand(1);
  c.list = c.registry->add_subcommand("list", "the models and licensees");
  c.show = c.registry->add_subcommand("show", "the copies of a model or of a licensee");
  c.show->add_option("name", c.name, "a model or licensee name")->required();
  c.exportCmd = c.registry->add_subcommand("export", "every table, as JSON, in key order");
  c.exportCmd->add_option("-o,--output", c.out, "write it to this file (default: stdout)");
  c.head = c.registry->add_subcommand("head",
    "print the registry's head, SEQ:DIGEST (its last commit's number and digest): publish it "
    "where nobody else can write, and give it to --expect-head to refuse an older file");
  c.upgrade = c.registry->add_subcommand("upgrade",
    "rewrite a registry of an older schema (1 to 3) as the current one, after checking what can "
    "be checked (row MACs and digest; version 1 has none, and the report says so)");
  c.upgrade->add_option("registry", c.registryFile, "the registry (SQLite)")->required();
  c.rotate = c.registry->add_subcommand("rotate",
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

bool CatalogueCommands::Chosen() const
{
  return *batch || *trace || *registry || *traceTrials;
}

int CatalogueCommands::Run() const
{
  if (*batch)
    return CmdBatch(*this);
  if (*trace)
    return CmdTrace(*this);
  if (*traceTrials)
  {
    RunTraceTrials(trials);
    return kExitOk;
  }
  return CmdRegistry(*this);
}
} // namespace meshmark
