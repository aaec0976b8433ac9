// SPDX-License-Identifier: GPL-3.0-or-later
#include "normal_bins_record.h"

#include <cmath>

#include "crypto/keyed_prf.h"
#include "records/owner_record.h"

#include <nlohmann/json.hpp>

#include <array>

namespace meshmark
{
namespace
{
constexpr const char* kFormat = "meshmark-normal-bins-record";
constexpr int kVersion = 1;

constexpr const char* kMacPurpose = "normal-bin-record-mac";
constexpr const char* kWhat = "a normal-bins record";

// A count or a small integer of the record: an integer JSON number within
// [lo, hi] (nlohmann's get<integer> of a float such as 1e104 is undefined
// behaviour; found by the record fuzz target).
template<class T>
T Integer(const nlohmann::json& v, const char* what, long long lo, long long hi)
{
  if (!v.is_number_integer())
    throw InputError(std::string("the record is damaged: ") + what + " is not an integer");
  const long long x = v.is_number_unsigned()
                        ? (v.get<unsigned long long>() > static_cast<unsigned long long>(hi)
                              ? hi + 1
                              : static_cast<long long>(v.get<unsigned long long>()))
                        : v.get<long long>();
  if (x < lo || x > hi)
    throw InputError(std::string("the record is damaged: ") + what + " is out of range");
  return static_cast<T>(x);
}

nlohmann::json Arr(const Direction& d)
{
  return nlohmann::json::array({ d[0], d[1], d[2] });
}

Direction Dir(const nlohmann::json& j)
{
  if (!j.is_array() || j.size() != 3)
    throw InputError("the record is damaged: a direction is not three numbers");
  return { j[0].get<double>(), j[1].get<double>(), j[2].get<double>() };
}

nlohmann::json Body(const NormalBinRecord& r)
{
  using nlohmann::json;
  const NormalBinLayout& L = r.layout;
  json bins = json::array();
  for (std::size_t b = 0; b < L.centres.size(); ++b)
    bins.push_back({ { "centre", Arr(L.centres[b]) },
      { "radius", L.radii[b] },
      { "u", Arr(L.frames[b].u) },
      { "v", Arr(L.frames[b].v) },
      { "com", json::array({ L.com[b][0], L.com[b][1] }) },
      { "faces", L.faces[b] },
      { "eligible", L.eligible[b] != 0 } });
  const NormalBinOptions& o = r.options;
  return { { "format", kFormat },
    { "version", kVersion },
    { "bits", r.bits },
    { "mesh", { { "vertices", r.vertices }, { "faces", r.faces } } },
    { "method",
      { { "delta_max", o.delta_max },
        { "alpha_deg", o.alpha_deg },
        { "beta_deg", o.beta_deg },
        { "w1", o.w1 },
        { "w2", o.w2 },
        { "iterations", o.iterations },
        { "refinements", o.refinements },
        { "search_range", o.search_range },
        { "reduce_range", o.reduce_range },
        { "optimiser", SimplexAlgorithmName(o.algorithm) },
        { "max_evaluations", o.max_evaluations },
        { "mean_cost", o.mean_cost },
        { "scale_constraints", o.scale_constraints },
        { "area_weighted", L.area_weighted },
        { "equal_regions", r.equal_regions },
        { "orientation", "connectivity" } } },
    { "bins", bins },
    { "registration", RegistrationReferenceJson(r.reference) } };
}

nlohmann::json Parse(const std::string& text)
{
  return ParseRecordText(text, kFormat, kVersion, kWhat);
}
} // namespace

std::string WriteNormalBinRecord(const NormalBinRecord& r, const std::string& key)
{
  return WriteSignedRecord(Body(r), key, kMacPurpose);
}

namespace
{
bool Finite(const Direction& d)
{
  return std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]);
}
double DotOf(const Direction& a, const Direction& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
bool Unit(const Direction& d)
{
  return Finite(d) && std::fabs(DotOf(d, d) - 1) < 1e-6;
}

// Values an authentic record can hold; a valid MAC over anything else
// means a forged or broken writer, and is refused all the same.
void CheckRecordValues(const NormalBinRecord& r)
{
  const auto bad = [](const std::string& what)
  { throw InputError("the record holds impossible values: " + what); };
  const std::size_t n = r.layout.centres.size();
  if (r.layout.radii.size() != n || r.layout.frames.size() != n || r.layout.com.size() != n ||
      r.layout.faces.size() != n || r.layout.eligible.size() != n)
    bad("the bins' fields do not have one entry per bin");
  std::size_t eligible = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double rad = r.layout.radii[i];
    if (!(rad > 0 && rad <= M_PI / 2))
      bad("bin " + std::to_string(i) + " has a radius outside (0, pi/2]");
    if (!Unit(r.layout.centres[i]) || !Unit(r.layout.frames[i].u) || !Unit(r.layout.frames[i].v))
      bad("bin " + std::to_string(i) + " has a centre or frame that is not a unit vector");
    if (!std::isfinite(r.layout.com[i][0]) || !std::isfinite(r.layout.com[i][1]))
      bad("bin " + std::to_string(i) + " has a non-finite centre of mass");
    if (r.layout.faces[i] > r.faces)
      bad("bin " + std::to_string(i) + " has more faces than the mesh");
    eligible += r.layout.eligible[i] != 0;
  }
  if (r.bits > eligible)
    bad("more bits than eligible bins");
  CheckRegistrationReference(r.reference);
  if (r.vertices == 0 || r.faces == 0)
    bad("the mesh's size is zero");
  if (r.options.iterations < 0 || r.options.refinements < 0 || r.options.max_evaluations < 0 ||
      !std::isfinite(r.options.delta_max) || !std::isfinite(r.options.alpha_deg) ||
      !std::isfinite(r.options.beta_deg) || !std::isfinite(r.options.w1) ||
      !std::isfinite(r.options.w2) || !std::isfinite(r.options.search_range))
    bad("the method parameters are out of range");
}
} // namespace

NormalBinRecord ReadNormalBinRecord(const std::string& text, const std::string& key)
{
  const nlohmann::json j = ReadSignedRecord(text, key, kFormat, kVersion, kMacPurpose, kWhat);
  NormalBinRecord r;
  try
  {
    r.bits = Integer<std::size_t>(j.at("bits"), "bits", 0, 1LL << 40);
    r.vertices =
      Integer<std::size_t>(j.at("mesh").at("vertices"), "the vertex count", 0, 1LL << 40);
    r.faces = Integer<std::size_t>(j.at("mesh").at("faces"), "the face count", 0, 1LL << 40);
    const auto& m = j.at("method");
    NormalBinOptions& o = r.options;
    o.delta_max = m.at("delta_max").get<double>();
    o.alpha_deg = m.at("alpha_deg").get<double>();
    o.beta_deg = m.at("beta_deg").get<double>();
    o.w1 = m.at("w1").get<double>();
    o.w2 = m.at("w2").get<double>();
    o.iterations = Integer<int>(m.at("iterations"), "iterations", 0, 1 << 30);
    o.refinements = Integer<int>(m.at("refinements"), "refinements", 0, 1 << 30);
    o.search_range = m.at("search_range").get<double>();
    o.reduce_range = m.at("reduce_range").get<bool>();
    o.algorithm = ParseSimplexAlgorithm(m.at("optimiser").get<std::string>());
    o.max_evaluations = Integer<int>(m.at("max_evaluations"), "max_evaluations", 0, 1 << 30);
    o.mean_cost = m.at("mean_cost").get<bool>();
    o.scale_constraints = m.at("scale_constraints").get<bool>();
    r.layout.area_weighted = m.at("area_weighted").get<bool>();
    r.equal_regions = m.at("equal_regions").get<bool>();
    for (const auto& b : j.at("bins"))
    {
      r.layout.centres.push_back(Dir(b.at("centre")));
      r.layout.radii.push_back(b.at("radius").get<double>());
      r.layout.frames.push_back({ Dir(b.at("u")), Dir(b.at("v")) });
      const auto& c = b.at("com");
      r.layout.com.push_back({ c.at(0).get<double>(), c.at(1).get<double>() });
      r.layout.faces.push_back(
        Integer<std::size_t>(b.at("faces"), "a bin's face count", 0, 1LL << 40));
      r.layout.eligible.push_back(b.at("eligible").get<bool>() ? 1 : 0);
    }
    r.reference = ParseRegistrationReference(j.at("registration"));
  }
  catch (const nlohmann::json::exception& e)
  {
    throw InputError(std::string("the record is incomplete: ") + e.what());
  }
  if (r.layout.centres.empty() || r.bits == 0 || r.bits > r.layout.centres.size() ||
      r.reference.points.size() % 3 != 0)
    throw InputError("the record is inconsistent (bins, bits or reference points)");
  CheckRecordValues(r);
  return r;
}

std::string ResignNormalBinRecord(const std::string& text, const std::string& key)
{
  return ResignRecord(text, key, kFormat, kVersion, kMacPurpose, kWhat);
}

void ReadRecordBins(const std::string& text,
  std::vector<Direction>& centres,
  std::vector<double>& radii)
{
  const nlohmann::json j = Parse(text);
  centres.clear();
  radii.clear();
  try
  {
    for (const auto& b : j.at("bins"))
    {
      centres.push_back(Dir(b.at("centre")));
      radii.push_back(b.at("radius").get<double>());
    }
  }
  catch (const nlohmann::json::exception& e)
  {
    throw InputError(std::string("the record is incomplete: ") + e.what());
  }
}
} // namespace meshmark
