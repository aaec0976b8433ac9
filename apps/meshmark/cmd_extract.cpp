// SPDX-License-Identifier: GPL-3.0-or-later
// meshmark extract: read a payload from a mesh (the shipped pipeline extract).
#include "cmd_support.h"
#include "command.h"

#include "crypto/payload_codec.h"
#include "formats/file_policy.h"

#include "vtkMeshMarkExtractFilter.h"

#include <CLI/CLI.hpp>

#include <iostream>

namespace meshmark::cli
{
namespace
{
int CmdExtract(const Common& o,
  const MarkOptions& m,
  const std::string& expectHex,
  const std::string& expectMessage,
  const std::string& falseAlarm)
{
  Setup(o);
  const std::string key = ResolveKey(o.keyFile, o.key);
  const bool bitsKnown = m.Method().blind || m.BitsGiven();
  std::string expect = expectHex;
  try
  {
    if (!expectMessage.empty())
    {
      if (!bitsKnown)
        throw std::invalid_argument(
          "give --bits N with --expect-message (N is the record's otherwise, unknown before "
          "reading it)");
      const std::size_t nb = m.ecc ? EccPayloadBits(m.bits) : static_cast<std::size_t>(m.bits);
      expect = BitsToHex(MessageToBits(expectMessage, nb));
    }
    if (!expect.empty() && bitsKnown)
      ParseHexBits(expect, m.ecc ? EccPayloadBits(m.bits) : static_cast<std::size_t>(m.bits));
    else if (m.ecc && bitsKnown)
      EccPayloadBits(static_cast<std::size_t>(m.bits));
  }
  catch (const std::invalid_argument& e)
  {
    throw CliError(kExitUsage,
      std::string(!expectMessage.empty() ? "--expect-message: "
                                         : (expect.empty() ? "--bits: " : "--expect: ")) +
        e.what());
  }
  Variables v = MarkVariables(o, m, key);
  if (!expect.empty())
    v["expect"] = expect;
  if (!falseAlarm.empty())
    v["false_alarm"] = falseAlarm;
  DeclareInputFile(o.input, "the input mesh");
  DeclareKeyFile(o.keyFile);
  if (m.Given("record"))
    DeclareInputFile(m.Value("record"), "the owner's record");
  if (!o.inspect.empty())
  {
    v["inspect"] = o.inspect;
    CheckOutputFile(o.inspect, "--inspect");
  }
  Pipeline p = Build("extract", v);
  RunPipeline(p, o);
  auto* x = vtkMeshMarkExtractFilter::SafeDownCast(p.Stage("extract"));
  nlohmann::json j = ExtractResultJson(x);
  j["input"] = o.input;
  j["stage_seconds"] = StageSecondsJson(p);
  if (o.json)
    PrintJson(j);
  else
  {
    std::cout << "bits:    " << x->GetBitsString() << "\npayload: " << x->GetPayloadHex();
    if (m.ecc)
      std::cout << (x->GetDecodedOk() ? "  (decoded, CRC ok)" : "  (CRC FAILED: not decoded)");
    std::cout << "\n";
    if (x->GetHasMessage())
      std::cout << "message: " << nlohmann::json(x->GetMessage()).dump() << "\n";
    if (x->GetCompared())
      std::cout << "BER:     " << x->GetBitErrorRate() << " against the expected payload " << expect
                << "\n";
    if (x->GetDetectionTest() == "none")
      std::cout << "mark:    undecided (give --expect PAYLOAD, or embed and extract with --ecc, "
                   "for a detection decision)\n";
    else
      std::cout << "mark:    " << (x->GetDetected() ? "DETECTED" : "not detected") << ", p-value "
                << x->GetPValue() << " (false alarm " << x->GetFalseAlarm() << ", "
                << x->GetDetectionTest() << " test, " << x->GetAgreeingBits() << " of "
                << x->GetNumberOfBitsRead() << " bits agree)\n";
  }
  return kExitOk;
}

class ExtractCommand : public Command
{
public:
  void Add(CLI::App& app) override
  {
    Sub = app.add_subcommand("extract", "extract a payload blindly (needs the key and N)");
    AddCommon(Sub, o, false);
    AddKey(Sub, o);
    AddMark(Sub, m, ParamUse::Extract);
    auto* expectHex =
      Sub->add_option("--expect", expect, "the payload (hex) that was embedded: reports the BER");
    Sub
      ->add_option("--expect-message",
        expectMessage,
        "the text that was embedded (--message): reports the BER, as --expect does")
      ->excludes(expectHex);
    Sub->add_option("--inspect", o.inspect, "also write the mesh with the BinId array used");
    Sub->add_option("--false-alarm",
      falseAlarm,
      "false-alarm probability of the detection decision: detected when p_value <= it (default "
      "1e-6; in (0, 0.5])");
  }
  int Run() override { return CmdExtract(o, m, expect, expectMessage, falseAlarm); }
  bool ReadsMeshes() const override { return true; }

private:
  Common o;
  MarkOptions m;
  std::string expect, expectMessage, falseAlarm;
};
} // namespace

std::unique_ptr<Command> MakeExtractCommand()
{
  return std::make_unique<ExtractCommand>();
}
} // namespace meshmark::cli
