// SPDX-License-Identifier: GPL-3.0-or-later
#include "description/method_description.h"

#include <stdexcept>

namespace meshmark
{
ParamDescription TextChoice(ParamDescription p)
{
  p.choice_as_text = true;
  return p;
}

MethodParam RecordParam()
{
  return {
    FileParam("record",
      "RecordFile",
      true,
      "the owner's record: written by the embedding, read by the extraction (never the key)"),
    ParamUse::Both,
    true
  };
}

ParamDescription MethodDescription::StrengthParam(ParamUse use) const
{
  ParamDescription p = NumberParam("strength",
    "Strength",
    default_strength,
    0,
    max_strength,
    use == ParamUse::Extract ? "the strength used at embedding: it scales the soft values only"
                             : "");
  if (use != ParamUse::Extract)
    p.help = "strength: " + strength_meaning;
  p.min_open = true;
  if (!blind && use == ParamUse::Extract)
  {
    p.default_value = "0"; // the record's
    p.min_open = false;
    p.help += " (0: the record's)";
  }
  return p;
}

std::vector<ParamDescription> CommonStageParams(ParamUse use)
{
  ParamDescription key;
  key.name = "key";
  key.type = ParamType::Secret;
  key.property = "KeyBytes";
  key.required = true;
  key.help = "the secret key's bytes (from C++ or the command; else key_file, else MESHMARK_KEY)";
  std::vector<ParamDescription> v{ key,
    FileParam("key_file",
      "KeyFile",
      false,
      "a file whose bytes are the key (one trailing newline stripped); the key, if given, comes "
      "first, MESHMARK_KEY last") };
  if (use == ParamUse::Embed)
  {
    ParamDescription payload;
    payload.name = "payload";
    payload.type = ParamType::String;
    payload.property = "PayloadHex";
    payload.required = true;
    payload.help = "the payload in hex, most significant bit of the first digit first";
    v.push_back(payload);
  }
  v.push_back(IntegerParam("bits", "NumberOfBits", 64, 1, 4096, "number of raw embedded bits N"));
  v.push_back(BooleanParam("ecc",
    "ErrorCorrection",
    use == ParamUse::Embed
      ? "error correction: CRC-16 + rate-1/2 convolutional code (the payload has N/2 - 22 bits)"
      : "decode the error-correcting layer (as at embedding)"));
  if (use == ParamUse::Extract)
    v.push_back(StringParam("expected_payload",
      "ExpectedPayloadHex",
      "",
      "the payload (hex) that was embedded: the run also reports the BER"));
  if (use == ParamUse::Extract)
  {
    ParamDescription fa = NumberParam("false_alarm",
      "FalseAlarm",
      1e-6,
      0,
      0.5,
      "false-alarm probability of the detection decision: detected when p_value <= it");
    fa.min_open = true;
    v.push_back(fa);
  }
  if (use == ParamUse::Embed)
    v.push_back(BooleanParam(
      "diagnostics", "Diagnostics", "fill output port 1 with diagnostic arrays (never the key)"));
  return v;
}

std::vector<ParamDescription> MethodDescription::StageParams(ParamUse use) const
{
  std::vector<ParamDescription> v = CommonStageParams(use);
  if (!blind && use == ParamUse::Extract)
    for (auto& p : v)
      if (p.name == "bits")
      {
        p.default_value = "0"; // the record's
        p.min = 0;
        p.help += " (0: the record's)";
      }
  v.push_back(StrengthParam(use));
  for (const auto& p : params)
    if (p.use == ParamUse::Both || p.use == use)
    {
      v.push_back(p.param);
      v.back().written = use == ParamUse::Embed && p.written_by_embed;
    }
  return v;
}

const MethodParam* MethodDescription::FindParam(const std::string& n) const
{
  for (const auto& p : params)
    if (p.param.name == n)
      return &p;
  return nullptr;
}

double MethodDescription::ResolveStrength(double strength) const
{
  if (strength == 0)
    return default_strength;
  return StrengthParam(ParamUse::Embed).CheckNumber(strength);
}

} // namespace meshmark
