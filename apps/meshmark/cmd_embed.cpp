// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark embed: embed a payload into a mesh (the shipped pipeline embed, or embed-copy with
// --keep-structure and whenever a PLY, OBJ, glTF or 3MF is written in its own format).
#include "cmd_support.h"
#include "command.h"

#include "crypto/payload_codec.h"
#include "formats/companions.h"
#include "formats/file_policy.h"
#include "formats/text.h"
#include "trial_support.h"

#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkReader.h"
#include "vtkMeshMarkWriter.h"
#include "vtkPolyData.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>

namespace meshmark::cli
{
namespace
{
// Whether a copy keeps its asset's structure without being asked: an asset
// format (PLY, OBJ, glTF, 3MF) written as itself, compressed or not as it was read.
bool SameAssetFormat(const std::string& input, const std::string& output)
{
  bool inGz = false, outGz = false;
  const std::string in = vtkMeshMarkReader::FormatOf(input, &inGz);
  const std::string out = vtkMeshMarkWriter::FormatOf(output, &outGz);
  return (in == "ply" || in == "obj" || in == "gltf" || in == "glb" || in == "3mf") && in == out &&
         inGz == outGz;
}

// The companions (an OBJ's material libraries and textures) beside the
// copy; a problem is a warning (the copy is written and marked).
nlohmann::json CompanionsBeside(const std::string& input, const std::string& output)
{
  nlohmann::json list = nlohmann::json::array();
  for (const Companion& c : CopyCompanions(input, output))
  {
    list.push_back({ { "name", c.name },
      { c.problem.empty() ? "status" : "problem", c.problem.empty() ? c.status : c.problem } });
    if (!c.problem.empty())
      std::cerr << "meshmark: warning: " << c.name << " (named by " << input
                << "): not beside the copy: " << c.problem << "\n";
  }
  return list;
}

int CmdEmbed(const Common& o,
  const MarkOptions& m,
  std::string payloadHex,
  const std::string& message)
{
  Setup(o);
  CheckOutputExtension(o.output);
  DeclareInputFile(o.input, "the input mesh");
  DeclareKeyFile(o.keyFile);
  CheckOutputFile(o.output, "the output");
  if (!o.inspect.empty())
  {
    CheckOutputExtension(o.inspect);
    CheckOutputFile(o.inspect, "--inspect");
  }
  // CLI11's range check lets NaN through (every comparison with it fails).
  if (std::isnan(m.targetMrms))
    throw CliError(kExitUsage, "--target-mrms: 'nan' is not a number in [1e-06, 10]");
  const std::string key = ResolveKey(o.keyFile, o.key);
  std::size_t payloadBits = static_cast<std::size_t>(m.bits);
  try
  {
    if (m.ecc)
      payloadBits = EccPayloadBits(payloadBits);
    if (!message.empty())
      payloadHex = BitsToHex(MessageToBits(message, payloadBits));
    if (payloadHex.empty())
      throw std::invalid_argument("give --payload HEX or --message TEXT");
    ParseHexBits(payloadHex, payloadBits); // validate before reading the mesh
  }
  catch (const std::invalid_argument& e)
  {
    throw CliError(kExitUsage, e.what());
  }
  Variables v = MarkVariables(o, m, key);
  if (m.Given("record"))
    CheckOutputFile(m.Value("record"), "the record");
  v["payload"] = payloadHex;
  v["output"] = o.output;
  if (!o.inspect.empty())
  {
    v["inspect"] = o.inspect;
    v["diagnostics"] = "true";
  }
  const bool keep = m.keepStructure || (!m.sanitized && SameAssetFormat(o.input, o.output));
  Pipeline p = Build(keep ? "embed-copy" : "embed", v);
  const auto t0 = std::chrono::steady_clock::now();
  Calibration cal;
  if (m.targetMrms > 0)
    cal = CalibrateToMrms(p, o, m.targetMrms);
  // The companions are staged before the run, which puts them in place with
  // the copy (the command's outputs go together): one refused, no copy.
  const nlohmann::json companions =
    keep ? CompanionsBeside(o.input, o.output) : nlohmann::json::array();
  RunPipeline(p, o);
  const double secs = Seconds(t0);
  auto* clean = vtkPolyData::SafeDownCast(p.Stage("sanitize")->GetOutputDataObject(0));
  auto* e = vtkMeshMarkEmbedFilter::SafeDownCast(p.Stage("embed"));
  auto* marked = vtkPolyData::SafeDownCast(e->GetOutputDataObject(0));
  const VertexDistortion d = MeasureVertexDistortion(clean, marked);
  nlohmann::json j = { { "method", m.method },
    { "input", o.input },
    { "output", o.output },
    { "bits", m.bits },
    { "payload", payloadHex },
    { "ecc", m.ecc },
    { "strength", e->GetStrengthUsed() },
    { "vertices", marked->GetNumberOfPoints() },
    { "faces", marked->GetNumberOfPolys() },
    { "vertex_rms_displacement_percent", d.rms_percent },
    { "vertex_max_displacement_percent", d.max_percent },
    { "seconds", secs },
    { "stage_seconds", StageSecondsJson(p) },
    { "unreached_bits", e->GetUnreachedBits() },
    { "coincident_vertices", d.coincident_vertices },
    { "seams_opened", d.seams_opened },
    { "seam_gap_max_percent", d.seam_gap_max_percent },
    { "keep_structure", keep },
    { "companions", companions },
    { "version", MESHMARK_VERSION } };
  if (m.targetMrms > 0)
  {
    j["target_mrms_percent"] = m.targetMrms;
    j["mrms_percent"] = cal.distortion;
    j["calibration_evaluations"] = cal.evaluations.size();
    const std::string shortfall = CalibrationShortfall(cal, m.targetMrms);
    if (!shortfall.empty())
    {
      j["calibration_shortfall"] = shortfall;
      std::cerr << "meshmark: warning: " << shortfall << "\n";
    }
  }
  if (!o.inspect.empty())
    j["inspect"] = o.inspect;
  // Warnings go to stderr whatever --quiet says: the copy was written, but
  // these bits will not read back.
  if (e->GetUnreachedBits() > 0)
    std::cerr << "meshmark: warning: " << e->GetUnreachedBits() << " of " << m.bits
              << " bits did not reach their target and will read as noise (a mesh too small "
                 "for this many bits? try fewer --bits)\n";
  if (d.seams_opened > 0)
    std::cerr << "meshmark: warning: "
              << trials::OpenedSeamsText(d.seams_opened, d.seam_gap_max_percent)
              << "; --merge-points --keep-structure marks the welded surface and keeps the "
                 "file's structure\n";
  if (o.json)
    PrintJson(j);
  else
    std::cout << "embedded " << m.bits << " bits (" << m.method << ", strength "
              << e->GetStrengthUsed() << ") into " << o.output << ": "
              << marked->GetNumberOfPoints() << " vertices, vertex displacement RMS "
              << d.rms_percent << " % / max " << d.max_percent
              << " % of the bounding-box diagonal, " << secs << " s\n";
  return kExitOk;
}

class EmbedCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("embed", "embed a payload into a mesh");
    AddCommon(Sub, o, true);
    AddKey(Sub, o);
    AddMark(Sub, m, ParamUse::Embed);
    auto* pay = Sub->add_option("--payload",
      payload,
      "payload in hex, most significant bit of the first digit first (N bits, or N/2-22 with "
      "--ecc)");
    Sub
      ->add_option("--message",
        message,
        "payload as text: its UTF-8 bytes, 8 bits each, MSB first, zero-padded to the payload size")
      ->excludes(pay);
    Sub
      ->add_option("--target-mrms",
        m.targetMrms,
        "calibrate the strength so that the MRMS (Metro-style, % of the bbox diagonal) is just "
        "under this budget, e.g. 0.02 (the benchmark's geometric operating point)")
      ->check(CLI::Range(1e-6, 10.0));
    auto* keep = Sub->add_flag("--keep-structure",
      m.keepStructure,
      "the copy keeps the input's structure: only points move; polygons stay polygons, point and "
      "cell arrays (texture coordinates, colours) are carried over, normals recomputed (the "
      "pipeline embed-copy, as batch jobs write; the default when a PLY, OBJ, glTF or 3MF is "
      "written as "
      "itself, which also puts an OBJ's .mtl and textures, or a glTF's images, beside the copy)");
    Sub
      ->add_flag("--sanitized",
        m.sanitized,
        "write the sanitized triangle mesh even when the output has the input's format")
      ->excludes(keep);
    Sub->add_option("--inspect",
      o.inspect,
      "also write a diagnostics mesh (BinId, Displacement, DisplacementMagnitude; never the key)");
  }
  int Run() override { return CmdEmbed(o, m, payload, message); }
  bool ReadsMeshes() const override { return true; }

private:
  Common o;
  MarkOptions m;
  std::string payload, message;
};
} // namespace

std::unique_ptr<Command> MakeEmbedCommand()
{
  return std::make_unique<EmbedCommand>();
}
} // namespace meshmark::cli
