// SPDX-License-Identifier: GPL-3.0-or-later
#include "owner_record.h"

#include "keyed_prf.h"
#include "mesh_formats.h"
#include "mesh_types.h"

#include <cmath>
#include <stdexcept>

namespace meshmark
{
std::string WriteSignedRecord(nlohmann::json body, const std::string& key, const char* purpose)
{
  body["mac"] = KeyedMac(key, purpose, body.dump());
  return body.dump(1) + "\n";
}

nlohmann::json ParseRecordText(const std::string& text,
  const char* format,
  RecordVersions version,
  const char* what)
{
  nlohmann::json j;
  try
  {
    j = nlohmann::json::parse(text);
  }
  catch (const nlohmann::json::exception&)
  {
    throw InputError("the record is not valid JSON (truncated or damaged?)");
  }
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
  return j;
}

nlohmann::json ReadSignedRecord(const std::string& text,
  const std::string& key,
  const char* format,
  RecordVersions version,
  const char* purpose,
  const char* what)
{
  nlohmann::json j = ParseRecordText(text, format, version, what);
  if (!j.contains("mac") || !j["mac"].is_string())
    throw InputError("the record has no MAC: it cannot be trusted");
  const std::string mac = j["mac"].get<std::string>();
  j.erase("mac");
  if (!MacEqual(mac, KeyedMac(key, purpose, j.dump())))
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
