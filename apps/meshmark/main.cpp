// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark: embed, extract and inspect 3D mesh watermarks from the shell.
// Thin by design: parse, build a (shipped) pipeline, run, report.
#include "commands.h"

#include "batch_cli.h"
#include "bench.h"
#include "cli_support.h"
#include "description/method_description.h"
#include "evaluation_error.h"
#include "formats/file_policy.h"
#include "formats/mesh_readers.h"
#include "formats/safe_output.h"
#include "null_trials.h"
#include "render.h"

#include "vtkMeshMarkOutputWindow.h"
#include "vtkMeshMarkReader.h"

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

using namespace meshmark;
using namespace meshmark::cli;

namespace
{
void AddCommon(CLI::App* c, Common& o, bool output)
{
  c->add_option("-i,--input", o.input, "input mesh file")->required();
  if (output)
    c->add_option("-o,--output", o.output, "output mesh file (.vtp, .ply, .obj, .stl, .off, .vtk)")
      ->required();
  c->add_flag("--json", o.json, "print one JSON object on stdout (progress and errors on stderr)");
  c->add_flag("-q,--quiet", o.quiet, "no progress output");
  c->add_option("--threads", o.threads, "worker threads (0 = all cores); output is the same")
    ->check(CLI::Range(0, 1024));
}

// Limits on what a reader accepts (every reader of the run).
struct ReadLimitOptions
{
  long long maxVertices = static_cast<long long>(ReadLimits::kDefaultMaxVertices);
  long long maxGzMiB = static_cast<long long>(ReadLimits::kDefaultMaxExpandedMiB);
};

void AddReadLimits(CLI::App* c, ReadLimitOptions& l)
{
  c->add_option("--max-vertices",
     l.maxVertices,
     "refuse a mesh file declaring more vertices than this, before reading it (default " +
       std::to_string(l.maxVertices) + ")")
    ->check(CLI::Range(1LL, 1000000000000LL));
  c->add_option("--max-gz-size",
     l.maxGzMiB,
     "refuse a gzip file expanding to more than this many MiB (default " +
       std::to_string(l.maxGzMiB) + ")")
    ->check(CLI::Range(1LL, 1LL << 30));
}

void AddKey(CLI::App* c, Common& o)
{
  c->add_option("--key-file",
    o.keyFile,
    "file whose bytes are the secret key (one trailing newline is stripped)");
  c->add_option("--key", o.key, "the key itself (visible to other users: prefer --key-file)");
}

void AddMark(CLI::App* c, MarkOptions& m, ParamUse use)
{
  m.use = use;
  c->add_option("--method", m.method, "watermarking method: " + MethodNames())
    ->required()
    ->check(CLI::IsMember(MethodNameList()));
  m.bitsOption = c->add_option("--bits",
                    m.bits,
                    use == ParamUse::Embed
                      ? "number of raw embedded bits N (default 64)"
                      : "number of raw embedded bits N (default 64; normal-bins: the record's)")
                   ->check(CLI::Range(1, 4096));
  c->add_flag("--ecc",
    m.ecc,
    "error correction: CRC-16 + rate-1/2 convolutional code; the payload has N/2-22 bits");
  std::string strengthHelp = use == ParamUse::Embed
                               ? "the method's strength; default and largest:"
                               : "the strength used at embedding (scales the soft values only); "
                                 "default:";
  for (const auto& d : Methods())
    strengthHelp += " " + d.name + " " + NumberText(d.default_strength) +
                    (use == ParamUse::Embed ? " (<= " + NumberText(d.max_strength) + ")" : "") +
                    (d.blind || use == ParamUse::Embed ? "" : " (the record's)") + ",";
  strengthHelp.pop_back();
  m.strengthOption = c->add_option("--strength", m.strength, strengthHelp)->type_name("NUMBER");
  c->add_flag("--merge-points",
    m.mergePoints,
    "merge coincident vertices when sanitizing (must match at extraction)");
  // Each method parameter once, with the methods that take it.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::pair<const MethodDescription*, const ParamDescription*>>>
    byName;
  for (const auto& d : Methods())
    for (const auto& p : d.params)
      if (Applies(p, use))
      {
        if (!byName.count(p.param.name))
          order.push_back(p.param.name);
        byName[p.param.name].push_back({ &d, &p.param });
      }
  for (const auto& name : order)
  {
    const auto& users = byName[name];
    std::string help;
    for (std::size_t i = 0; i < users.size(); ++i)
    {
      const bool sameAsNext = i + 1 < users.size() &&
                              users[i + 1].second->help == users[i].second->help &&
                              DefaultText(*users[i + 1].second) == DefaultText(*users[i].second);
      help += (help.empty() || help.back() == ' ' ? "" : "; ") + users[i].first->name +
              (sameAsNext ? ", " : ": " + users[i].second->help + DefaultText(*users[i].second));
    }
    const ParamDescription& p = *users.front().second;
    if (p.type == ParamType::Boolean)
      m.option[name] = c->add_flag(p.Flag(), m.flag[name], help);
    else
      m.option[name] = c->add_option(p.Flag(), m.text[name], help)
                         ->type_name(p.type == ParamType::Integer  ? "INT"
                                     : p.type == ParamType::Number ? "NUMBER"
                                     : p.type == ParamType::Choice ? "CHOICE"
                                     : p.type == ParamType::File   ? "FILE"
                                                                   : "TEXT");
  }
}

} // namespace

bool MarkOptions::Given(const std::string& name) const
{
  auto it = option.find(name);
  return it != option.end() && it->second->count() > 0;
}
bool MarkOptions::BitsGiven() const
{
  return bitsOption && bitsOption->count() > 0;
}
bool MarkOptions::StrengthGiven() const
{
  return strengthOption && strengthOption->count() > 0;
}

int main(int argc, char** argv)
{
  vtkMeshMarkOutputWindow::Install();
  CLI::App app{ "meshmark " MESHMARK_VERSION
                ": robust invisible watermarks in the geometry of 3D triangle meshes" };
  app.require_subcommand(1);
  app.set_version_flag("--version", MESHMARK_VERSION);
  app.footer("Exit codes: 0 ok, 1 processing failure, 2 usage error, 3 bad input, 4 output not "
             "written, 5 batch: some files failed.\nKeys: --key-file FILE or MESHMARK_KEY.");

  Common o;
  MarkOptions m, mx; // embed's and extract's
  std::string payload, message, expect, pipelineFile;
  std::vector<std::string> sets, attackSpecs;
  std::uint64_t seed = 0;
  bool list = false, mergePoints = false;

  auto* embed = app.add_subcommand("embed", "embed a payload into a mesh");
  AddCommon(embed, o, true);
  AddKey(embed, o);
  AddMark(embed, m, ParamUse::Embed);
  auto* pay = embed->add_option("--payload",
    payload,
    "payload in hex, most significant bit of the first digit first (N bits, or N/2-22 with --ecc)");
  embed
    ->add_option("--message",
      message,
      "payload as text: its UTF-8 bytes, 8 bits each, MSB first, zero-padded to the payload size")
    ->excludes(pay);
  embed
    ->add_option("--target-mrms",
      m.targetMrms,
      "calibrate the strength so that the MRMS (Metro-style, % of the bbox diagonal) is just "
      "under this budget, e.g. 0.02 (the benchmark's geometric operating point)")
    ->check(CLI::Range(1e-6, 10.0));
  embed->add_flag("--keep-structure",
    m.keepStructure,
    "the copy keeps the input's structure: only points move; polygons stay polygons, point and "
    "cell arrays (texture coordinates, colours) are carried over, normals recomputed (the "
    "pipeline embed-copy, as batch jobs write; default: the sanitized triangle mesh)");
  embed->add_option("--inspect",
    o.inspect,
    "also write a diagnostics mesh (BinId, Displacement, DisplacementMagnitude; never the key)");

  auto* extract = app.add_subcommand("extract", "extract a payload blindly (needs the key and N)");
  AddCommon(extract, o, false);
  AddKey(extract, o);
  AddMark(extract, mx, ParamUse::Extract);
  auto* expectHex =
    extract->add_option("--expect", expect, "the payload (hex) that was embedded: reports the BER");
  std::string expectMessage;
  extract
    ->add_option("--expect-message",
      expectMessage,
      "the text that was embedded (--message): reports the BER, as --expect does")
    ->excludes(expectHex);
  extract->add_option("--inspect", o.inspect, "also write the mesh with the BinId array used");
  std::string falseAlarm;
  extract->add_option("--false-alarm",
    falseAlarm,
    "false-alarm probability of the detection decision: detected when p_value <= it (default "
    "1e-6; in (0, 0.5])");

  bool methodsJson = false, stagesJson = false, stagesXml = false;
  auto* methods = app.add_subcommand(
    "methods", "list the methods: strength, parameters (type, default, domain), stages");
  methods->add_flag("--json", methodsJson, "print one JSON object on stdout");
  auto* stagesCmd = app.add_subcommand(
    "stages", "list the pipeline stages: VTK class, ports, parameters (for meshmark run)");
  stagesCmd->add_flag("--json", stagesJson, "print one JSON object on stdout");
  stagesCmd->add_flag("--paraview-xml",
    stagesXml,
    "print the ParaView plugin's server-manager XML (one proxy per stage)");

  auto* info = app.add_subcommand("info", "report a mesh's topology as read and after sanitizing");
  AddCommon(info, o, false);
  info->add_flag("--merge-points", mergePoints, "merge coincident vertices when sanitizing");

  auto* run = app.add_subcommand("run", "run a pipeline described in JSON");
  run->add_option("pipeline", pipelineFile, "pipeline description (JSON)")->required();
  run->add_option("--set", sets, "set a pipeline variable: NAME=VALUE (repeatable)");
  run->add_flag("--json", o.json, "print one JSON object on stdout");
  run->add_flag("-q,--quiet", o.quiet, "no progress output");
  run->add_option("--threads", o.threads, "worker threads (0 = all cores)");
  AddKey(run, o);

  auto* attack = app.add_subcommand("attack", "apply benchmark attacks in order: NAME[:LEVEL] ...");
  attack->add_option("attacks", attackSpecs, "attacks, e.g. noise:0.3 similarity reorder");
  attack->add_option("-i,--input", o.input, "input mesh file");
  attack->add_option("-o,--output", o.output, "output mesh file");
  attack->add_option("--seed", seed, "seed of the attacks' randomness (default 0)");
  attack->add_flag("--list", list, "list the attacks, their units and the protocol's levels");
  std::string attackWith;
  attack->add_option("--with",
    attackWith,
    "an attack of two copies (collusion: average): the other licensee's copy of the same model, "
    "e.g. average --with b.vtp");
  attack->add_flag("--json", o.json, "print JSON on stdout");
  attack->add_flag("-q,--quiet", o.quiet, "no progress output");

  std::string compareRef, compareDis;
  int samples = 200000;
  auto* compare = app.add_subcommand(
    "compare", "distortion of a mesh against a reference: MRMS and Hausdorff (Metro-style)");
  compare->add_option("reference", compareRef, "the reference (original) mesh")->required();
  compare->add_option("distorted", compareDis, "the distorted (e.g. watermarked) mesh")->required();
  compare->add_option("--samples", samples, "area-uniform samples per surface (default 200000)")
    ->check(CLI::Range(100, 100000000));
  compare->add_flag("--json", o.json, "print one JSON object on stdout");
  compare->add_flag("-q,--quiet", o.quiet, "no progress output");
  compare->add_option("--threads", o.threads, "worker threads (0 = all cores)");

  RenderOptions render;
  std::string renderSize = "1024x768";
  auto* renderCmd = app.add_subcommand("render",
    "write a PNG picture of a mark: the displacement from the original, strips or bins, or the "
    "soft values of an extraction (offscreen; under xvfb-run when there is no X display)");
  renderCmd->add_option("-i,--input", render.input, "the mesh (a marked copy, an --inspect file)");
  renderCmd->add_option("--reference",
    render.reference,
    "colour by the displacement from this original (per vertex when the vertices correspond, "
    "else the distance to its surface)");
  renderCmd->add_option("--array",
    render.array,
    "colour by this point or cell array (ids such as StripId or BinId on categorical colours); "
    "default: DisplacementMagnitude, StripId, BinId or GeodesicDistance, the first there");
  renderCmd->add_option("--extract-json",
    render.extract_json,
    "a bar chart of the soft value of every bit, from the output of extract --json");
  renderCmd->add_option("-o,--output", render.output, "the picture (.png)")->required();
  renderCmd->add_option("--size", renderSize, "width x height in pixels (default 1024x768)");
  renderCmd->add_option("--title", render.title, "the title (default: what is shown)");
  renderCmd->add_flag("-q,--quiet", render.quiet, "no progress output");

  NullTrialOptions nullTrials;
  auto* nullCmd = app.add_subcommand("null-trials",
    "validate the detection p-value: extractions from meshes without the mark (unmarked, "
    "attacked, marked under another key, payload or method), and marked copies after every "
    "protocol attack; writes a report (KS test, rates against the nominal ones, QQ plot, ROC)");
  nullCmd->add_option("--method", nullTrials.method, "the method")
    ->required()
    ->check(CLI::IsMember(MethodNameList()));
  nullCmd->add_option("--trials", nullTrials.trials, "null trials (default 10000)")
    ->check(CLI::Range(1, 100000000));
  nullCmd->add_option("--mesh-dir", nullTrials.mesh_dir, "folder of meshes (every one is used)")
    ->required();
  nullCmd->add_option("--meshes", nullTrials.meshes, "only these meshes of --mesh-dir");
  nullCmd->add_option("--positive-meshes",
    nullTrials.positive_meshes,
    "meshes of --mesh-dir to mark and attack for the detection rates and the ROC");
  nullCmd->add_option("--bits", nullTrials.bits, "raw bits N (default 64)")
    ->check(CLI::Range(8, 4096));
  nullCmd->add_option("--seed", nullTrials.seed, "seed of the trials (default 1)");
  nullCmd->add_option("--jobs", nullTrials.jobs, "parallel jobs (default: one per core)")
    ->check(CLI::Range(0, 256));
  nullCmd->add_option("--out", nullTrials.out, "report folder")->required();
  nullCmd->add_flag("-q,--quiet", nullTrials.quiet, "no progress output");

  CatalogueCommands catalogue;
  AddCatalogueCommands(app, catalogue);

  ReadLimitOptions limits;
  for (CLI::App* c :
    { embed, extract, info, run, attack, compare, renderCmd, catalogue.batch, catalogue.trace })
    AddReadLimits(c, limits);

  BenchOptions bench;
  auto* benchCmd = app.add_subcommand("bench",
    "run the benchmark: methods x meshes x operating points x trials x attacks (resumable)");
  benchCmd->add_option("config", bench.config, "benchmark configuration (JSON)")->required();
  benchCmd->add_option("--out",
    bench.out,
    "output folder (cells/, results.*, report.md, plots/); required but with --rebuild-cell");
  benchCmd->add_option("--jobs", bench.jobs, "parallel jobs (default: one per core)")
    ->check(CLI::Range(0, 256));
  benchCmd->add_option("--rebuild-cell",
    bench.rebuild_cell,
    "embed one cell again (its id: a file name under cells/ without .json) and write its marked "
    "mesh to --marked-out: the embedding the cell measured, for a picture");
  benchCmd->add_option("--marked-out", bench.marked_out, "the marked mesh of --rebuild-cell");
  benchCmd->add_flag("--report-only",
    bench.report_only,
    "compute no cell: write the reports from the cells done so far (a partial report says how "
    "many of the configuration's cells it holds)");
  benchCmd->add_flag("--json", bench.json, "print a JSON summary on stdout");
  benchCmd->add_flag("-q,--quiet", bench.quiet, "no progress output");

  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::ParseError& e)
  {
    const int r = app.exit(e);
    return r == 0 ? kExitOk : kExitUsage;
  }

  vtkMeshMarkReader::SetDefaultLimits(limits.maxVertices, limits.maxGzMiB);
  // Outputs appear together at the end of a successful run, or not at all;
  // an interrupt removes the temporary files; a file-size limit is an
  // error to report (exit 4), not a signal.
  InstallTempFileCleanup();
  std::signal(SIGXFSZ, SIG_IGN);
  // The bench writes each cell as it finishes (it resumes from them), and
  // so does a batch (each copy in its worker).
  std::optional<OutputGroup> outputs;
  if (!*benchCmd && !*nullCmd && !*catalogue.batch && !*catalogue.traceTrials)
    outputs.emplace();
  // What the run reads and writes, for the output policy (file_policy.h);
  // the bench and the trials write into their own --out folder, a batch
  // opens scopes of its own.
  std::optional<RunFiles> runFiles;
  if (!*benchCmd && !*nullCmd && !*catalogue.traceTrials)
    runFiles.emplace();
  auto dispatch = [&]() -> int
  {
    if (*embed)
      return CmdEmbed(o, m, payload, message);
    if (*extract)
      return CmdExtract(o, mx, expect, expectMessage, falseAlarm);
    if (*methods)
      return CmdMethods(methodsJson);
    if (*stagesCmd)
      return CmdStages(stagesJson, stagesXml);
    if (*info)
      return CmdInfo(o, mergePoints);
    if (*run)
      return CmdRun(o, pipelineFile, sets);
    if (*attack)
      return CmdAttack(o, attackSpecs, seed, list, attackWith);
    if (*compare)
      return CmdCompare(o, compareRef, compareDis, samples);
    if (*benchCmd)
      return RunBench(bench);
    if (catalogue.Chosen())
      return catalogue.Run();
    if (*nullCmd)
    {
      RunNullTrials(nullTrials);
      return kExitOk;
    }
    if (*renderCmd)
    {
      if (std::sscanf(renderSize.c_str(), "%dx%d", &render.width, &render.height) != 2)
        throw CliError(kExitUsage, "--size takes WIDTHxHEIGHT, e.g. 1024x768");
      // VTK's OpenGL window needs an X server: without a display, run again
      // under a virtual one.
      if (!std::getenv("DISPLAY") && !std::getenv("MESHMARK_UNDER_XVFB"))
      {
        setenv("MESHMARK_UNDER_XVFB", "1", 1);
        // -a finds a free display from -n on; starting from one of our own
        // makes two renders started at once unlikely to race for the same.
        std::vector<std::string> args = { "xvfb-run",
          "-a",
          "-n",
          std::to_string(100 + getpid() % 20000),
          "-s",
          "-screen 0 1280x1024x24" };
        char self[4096];
        const ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
        self[len > 0 ? len : 0] = '\0';
        for (int i = 0; i < argc; ++i)
          args.push_back(i == 0 && len > 0 ? std::string(self) : std::string(argv[i]));
        std::vector<char*> cargs;
        for (auto& a : args)
          cargs.push_back(a.data());
        cargs.push_back(nullptr);
        execvp("xvfb-run", cargs.data());
        throw CliError(kExitFailure,
          "render needs an X display: none is set and xvfb-run is missing (apt-get install xvfb "
          "xauth)");
      }
      return RenderPicture(render);
    }
    return kExitUsage;
  };
  try
  {
    const int rc = dispatch();
    if (rc == kExitOk && outputs)
      outputs->Commit();
    return rc;
  }
  catch (const OutputError& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return kExitOutput;
  }
  catch (const CliError& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return e.code;
  }
  catch (const EvaluationError& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return static_cast<int>(e.kind);
  }
  catch (const std::invalid_argument& e)
  {
    std::cerr << "meshmark: error: " << e.what() << "\n";
    return kExitUsage;
  }
  catch (const std::exception& e)
  {
    std::cerr << "meshmark: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitUsage;
}
