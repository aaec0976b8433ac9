// SPDX-License-Identifier: GPL-3.0-or-later
#include "records/owner_record.h"

#include "crypto/keyed_prf.h"
#include "formats/file_policy.h"
#include "formats/mesh_formats.h"
#include "formats/text.h"
#include "mesh/mesh_types.h"

#include <cmath>
#include <stdexcept>

namespace meshmark
{
namespace
{
// The record's layout: its members as `body.dump(1)` gives them, then the
// MAC as the last member, on a line of its own:
//   {
//    "format": ...,
//    ...
//    "version": 2,
//    "mac": "<64 hex digits>"
//   }
// The MAC is HMAC-SHA256 (under the record kind's subkey, purpose
// "<purpose>.bytes") of every byte before `,\n "mac": "`, so it is checked
// over the file's bytes before anything is parsed. Records written before
// (the MAC of the re-serialised members, purpose "<purpose>") stay
// readable: a bounded parse, then that MAC.
const std::string kMacLead = ",\n \"mac\": \"";
const std::string kMacTail = "\"\n}\n";
constexpr std::size_t kMacHexDigits = 64;

std::string BytesPurpose(const char* purpose)
{
  return std::string(purpose) + ".bytes";
}

// The signed bytes of text in the current layout (a view into it), or false.
bool SignedPart(const std::string& text, std::string_view& part, std::string& mac)
{
  const std::size_t trailer = kMacLead.size() + kMacHexDigits + kMacTail.size();
  if (text.size() <= trailer + 1)
    return false;
  const std::size_t at = text.size() - trailer;
  if (text.compare(at, kMacLead.size(), kMacLead) != 0 ||
      text.compare(text.size() - kMacTail.size(), kMacTail.size(), kMacTail) != 0)
    return false;
  mac = text.substr(at + kMacLead.size(), kMacHexDigits);
  for (char c : mac)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')))
      return false;
  part = std::string_view(text).substr(0, at);
  return true;
}

nlohmann::json ParseBoundedRecord(const std::string& text)
{
  std::string why;
  nlohmann::json j = ParseJsonBounded(text, kMaxRecordDepth, &why);
  if (j.is_discarded())
    throw InputError(why.rfind("nested", 0) == 0
                       ? "the record is " + why + " (no record is): refused"
                       : "the record is not valid JSON (truncated or damaged?)");
  return j;
}

// The format and version checks of a parsed record.
void CheckFormat(const nlohmann::json& j,
  const char* format,
  RecordVersions version,
  const char* what)
{
  // (value("format", ...) would throw a type error for a format that is not
  // a string: found by the record fuzz target.)
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() ||
      j["format"].get<std::string>() != format)
    throw InputError(std::string("this file is not ") + what);
  const nlohmann::json v = j.contains("version") ? j["version"] : nlohmann::json();
  if (!v.is_number_integer() || v.get<long long>() < version.oldest ||
      v.get<long long>() > version.newest)
    throw InputError(
      "record version " + v.dump() + " is not supported (this meshmark reads " +
      (version.oldest == version.newest ? "version " + std::to_string(version.newest)
                                        : "versions " + std::to_string(version.oldest) + " to " +
                                            std::to_string(version.newest)) +
      ")");
}
} // namespace

std::string WriteSignedRecord(nlohmann::json body, const std::string& key, const char* purpose)
{
  body.erase("mac");
  std::string text = body.dump(1);
  // An object's dump ends with "\n}" (or is "{}").
  if (text.size() < 2 || text.compare(text.size() - 2, 2, "\n}") != 0)
    throw std::invalid_argument("a record is a JSON object with members");
  text.resize(text.size() - 2);
  const std::string mac = KeyedMacer(key, BytesPurpose(purpose)).Mac(text);
  return text + kMacLead + mac + kMacTail;
}

nlohmann::json ParseRecordText(const std::string& text,
  const char* format,
  RecordVersions version,
  const char* what)
{
  std::string_view part;
  std::string mac;
  if (!SignedPart(text, part, mac) && text.size() > kMaxLegacyRecordBytes)
    throw InputError("the record is larger than a record of its layout can be (" +
                     std::to_string(text.size()) + " bytes)");
  nlohmann::json j = ParseBoundedRecord(text);
  CheckFormat(j, format, version, what);
  return j;
}

nlohmann::json ReadSignedRecord(const std::string& text,
  const std::string& key,
  const char* format,
  RecordVersions version,
  const char* purpose,
  const char* what)
{
  std::string_view part;
  std::string mac;
  if (SignedPart(text, part, mac))
  {
    // The MAC over the file's bytes first: nothing of an unauthentic
    // record is parsed.
    if (!MacEqual(mac, KeyedMacer(key, BytesPurpose(purpose)).Mac(part)))
      throw InputError("the record does not authenticate with this key: it was edited, or "
                       "belongs to another key");
    nlohmann::json j = ParseBoundedRecord(text);
    CheckFormat(j, format, version, what);
    j.erase("mac");
    return j;
  }
  // A record of the earlier layout: bounded in size and depth, then its MAC.
  if (text.size() > kMaxLegacyRecordBytes)
    throw InputError("the record is larger than a record of its layout can be (" +
                     std::to_string(text.size()) + " bytes): refused before parsing it");
  nlohmann::json j = ParseBoundedRecord(text);
  CheckFormat(j, format, version, what);
  if (!j.contains("mac") || !j["mac"].is_string())
    throw InputError("the record has no MAC: it cannot be trusted");
  const std::string old = j["mac"].get<std::string>();
  j.erase("mac");
  if (!MacEqual(old, KeyedMac(key, purpose, j.dump())))
    throw InputError("the record does not authenticate with this key: it was edited, or "
                     "belongs to another key");
  return j;
}

std::string ResignRecord(const std::string& text,
  const std::string& key,
  const char* format,
  RecordVersions version,
  const char* purpose,
  const char* what)
{
  nlohmann::json j = ParseRecordText(text, format, version, what);
  j.erase("mac");
  return WriteSignedRecord(std::move(j), key, purpose);
}

nlohmann::json RegistrationReferenceJson(const RegistrationReference& r)
{
  using nlohmann::json;
  json axes = json::array();
  for (const auto& a : r.axes)
    axes.push_back(json::array({ a[0], a[1], a[2] }));
  return { { "centre", json::array({ r.centre[0], r.centre[1], r.centre[2] }) },
    { "axes", axes },
    { "eigenvalues", json::array({ r.eigenvalues[0], r.eigenvalues[1], r.eigenvalues[2] }) },
    { "scale", r.scale },
    { "diagonal", r.diagonal },
    { "points", r.points } };
}

RegistrationReference ParseRegistrationReference(const nlohmann::json& g)
{
  RegistrationReference r;
  auto triple = [](const nlohmann::json& v)
  {
    if (!v.is_array() || v.size() != 3)
      throw InputError("the record is damaged: a vector is not three numbers");
    return std::array<double, 3>{ v[0].get<double>(), v[1].get<double>(), v[2].get<double>() };
  };
  r.centre = triple(g.at("centre"));
  r.eigenvalues = triple(g.at("eigenvalues"));
  for (std::size_t k = 0; k < 3; ++k)
    r.axes[k] = triple(g.at("axes").at(k));
  r.scale = g.at("scale").get<double>();
  r.diagonal = g.at("diagonal").get<double>();
  r.points = g.at("points").get<std::vector<double>>();
  return r;
}

std::size_t RecordCount(const nlohmann::json& v, const char* what, std::size_t hi)
{
  if (!v.is_number_integer() || v.get<long long>() < 0 ||
      static_cast<unsigned long long>(v.get<long long>()) > hi)
    throw InputError(std::string("the record is damaged: ") + what + " is not a count");
  return static_cast<std::size_t>(v.get<long long>());
}

double RecordFinite(const nlohmann::json& v, const char* what)
{
  if (!v.is_number())
    throw InputError(std::string("the record is damaged: ") + what + " is not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x))
    throw InputError(std::string("the record holds impossible values: ") + what);
  return x;
}

void CheckRegistrationReference(const RegistrationReference& g)
{
  const auto bad = [](const std::string& what)
  { throw InputError("the record holds impossible values: " + what); };
  const auto unit = [](const std::array<double, 3>& d)
  {
    return std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]) &&
           std::fabs(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - 1) < 1e-6;
  };
  if (!(std::isfinite(g.scale) && g.scale > 0) || !(std::isfinite(g.diagonal) && g.diagonal > 0))
    bad("the registration scale and diagonal must be finite and positive");
  for (std::size_t a = 0; a < 3; ++a)
  {
    if (!unit(g.axes[a]) || !std::isfinite(g.centre[a]) || !std::isfinite(g.eigenvalues[a]))
      bad("the registration frame is not finite unit axes");
    for (std::size_t b = a + 1; b < 3; ++b)
      if (std::fabs(g.axes[a][0] * g.axes[b][0] + g.axes[a][1] * g.axes[b][1] +
                    g.axes[a][2] * g.axes[b][2]) > 1e-6)
        bad("the registration axes are not orthogonal");
  }
  if (g.points.empty() || g.points.size() % 3 != 0)
    bad("the registration points are not xyz triples");
  for (double v : g.points)
    if (!std::isfinite(v))
      bad("a registration sample is not finite");
}

std::string ReadRecordFile(const std::string& path, const char* method)
{
  if (path.empty())
    throw std::invalid_argument(
      std::string(method) + " extraction needs the owner's record (--record FILE)");
  DeclareInputFile(path, "the owner's record");
  try
  {
    return ReadFileBytes(path, kMaxRecordFileBytes);
  }
  catch (const InputError& e)
  {
    throw InputError(std::string("record ") + e.what());
  }
}

std::size_t RecordBits(std::size_t asked, std::size_t recorded)
{
  if (asked != 0 && asked != recorded)
    throw std::invalid_argument("the record is for " + std::to_string(recorded) + " bits, " +
                                std::to_string(asked) + " asked for (--bits)");
  return recorded;
}
} // namespace meshmark
