// SPDX-License-Identifier: GPL-3.0-or-later
// The surface-private record: written, re-signed and read (signed, with the
// patches, the samples, their normals and the smoothing templates).
#include "surface_private_detail.h"

#include "formats/text.h"
#include "geometry/mesh_geometry.h"
#include "records/owner_record.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace meshmark
{
using namespace surface_detail;
namespace
{
constexpr const char* kFormat = "meshmark-surface-private-record";
constexpr int kVersion = 2; // 1: one layer, a plain key permutation of the patches
constexpr const char* kMacPurpose = "surface-record-mac";
constexpr const char* kWhat = "a surface-private record";
constexpr double kCoordinateScale = 16777216.0; // 2^24 per diagonal
constexpr double kNormalScale = 32767.0;

// Integers as base64 of their little-endian bytes (width 2 or 4), and back;
// a value that does not fit is a writer's bug (std::logic_error).
std::string PackIntegers(const std::vector<long long>& v, int width)
{
  std::string bytes;
  bytes.reserve(v.size() * static_cast<std::size_t>(width));
  const long long hi = width == 2 ? 32767 : 2147483647LL;
  for (const long long x : v)
  {
    if (x > hi || x < -hi - 1)
      throw std::logic_error("surface-private: a record value does not fit its width");
    const auto u = static_cast<unsigned long long>(x);
    for (int k = 0; k < width; ++k)
      bytes.push_back(static_cast<char>((u >> (8 * k)) & 0xFF));
  }
  return Base64Encode(bytes);
}

std::vector<long long> UnpackIntegers(const nlohmann::json& j, int width, const char* what)
{
  std::string bytes;
  if (!j.is_string() || !Base64Decode(j.get<std::string>(), bytes) ||
      bytes.size() % static_cast<std::size_t>(width) != 0)
    throw InputError(std::string("the record is damaged: ") + what + " is not base64 integers");
  std::vector<long long> v(bytes.size() / static_cast<std::size_t>(width));
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    unsigned long long u = 0;
    for (int k = width - 1; k >= 0; --k)
      u = (u << 8) | static_cast<unsigned char>(
                       bytes[i * static_cast<std::size_t>(width) + static_cast<std::size_t>(k)]);
    const unsigned long long sign = 1ULL << (8 * width - 1);
    v[i] = static_cast<long long>(u ^ sign) - static_cast<long long>(sign); // sign-extend
  }
  return v;
}
} // namespace

namespace surface_detail
{
PatchBits RecordPatchBits(const SurfacePrivateRecord& rec, const std::string& key)
{
  return rec.version == 1 ? SurfacePatchBits(key, rec.patches.centres.size(), rec.bits)
                          : SpreadPatchBits(key, rec.patches, rec.bits);
}
} // namespace surface_detail

std::string WriteSurfaceRecord(const SurfacePrivateRecord& r, const std::string& key)
{
  using nlohmann::json;
  json centres = json::array();
  for (const auto& c : r.patches.centres)
    centres.push_back(json::array({ c[0], c[1], c[2] }));
  const double unit = r.reference.diagonal / kCoordinateScale;
  std::vector<long long> at(r.samples.size()), dir(r.normals.size());
  for (std::size_t i = 0; i < r.samples.size(); ++i)
    at[i] = std::llround((r.samples[i] - r.reference.centre[i % 3]) / unit);
  for (std::size_t i = 0; i < r.normals.size(); ++i)
    dir[i] = std::llround(r.normals[i] * kNormalScale);
  json templates = json::array();
  for (std::size_t t = 0; t < r.templates.size(); ++t)
  {
    std::vector<long long> q(r.templates[t].size());
    for (std::size_t i = 0; i < q.size(); ++i)
      q[i] = std::llround(r.templates[t][i] / unit);
    templates.push_back(
      { { "iterations", kSmoothingTemplates[t] }, { "moves", PackIntegers(q, 4) } });
  }
  const json body = { { "format", kFormat },
    { "version", kVersion },
    { "bits", r.bits },
    { "strength", r.strength },
    { "mesh", { { "vertices", r.vertices }, { "faces", r.faces } } },
    { "centres", centres },
    { "depths", r.patches.depth },
    { "layers", r.patches.layers },
    { "assignment", "spread" },
    { "encoding", "base64 little-endian int32 (normals int16)" },
    { "samples", PackIntegers(at, 4) },
    { "normals", PackIntegers(dir, 2) },
    { "smoothing", templates },
    { "registration", RegistrationReferenceJson(r.reference) } };
  return WriteSignedRecord(body, key, kMacPurpose);
}

std::string ResignSurfaceRecord(const std::string& text, const std::string& key)
{
  return ResignRecord(text, key, kFormat, { 1, kVersion }, kMacPurpose, kWhat);
}

SurfacePrivateRecord ReadSurfaceRecord(const std::string& text, const std::string& key)
{
  const nlohmann::json j =
    ReadSignedRecord(text, key, kFormat, { 1, kVersion }, kMacPurpose, kWhat);
  SurfacePrivateRecord r;
  try
  {
    r.version = j.at("version").get<int>();
    if (r.version >= 2)
    {
      r.patches.layers = RecordCount(j.at("layers"), "the layers", 64);
      if (j.at("assignment") != "spread")
        throw InputError("the record's patch assignment is not one this version reads");
    }
    r.bits = RecordCount(j.at("bits"), "bits", 4096);
    r.strength = RecordFinite(j.at("strength"), "the strength");
    r.vertices = RecordCount(j.at("mesh").at("vertices"), "the vertex count", 1ULL << 40);
    r.faces = RecordCount(j.at("mesh").at("faces"), "the face count", 1ULL << 40);
    r.reference = ParseRegistrationReference(j.at("registration"));
    CheckRegistrationReference(r.reference);
    const auto& c = j.at("centres");
    const auto& d = j.at("depths");
    const std::size_t L = r.patches.layers;
    if (!c.is_array() || !d.is_array() || c.size() != d.size() || c.size() < r.bits ||
        c.size() > kMaxPatches || L == 0 || c.size() % L != 0 ||
        (r.version >= 2 && (r.bits == 0 || (c.size() / L) % r.bits != 0)) ||
        (L > 1 && c.size() - c.size() / L > kMaxSharedUnknowns))
      throw InputError("the record's centres and depths do not match its bits");
    for (std::size_t k = 0; k < c.size(); ++k)
    {
      if (!c[k].is_array() || c[k].size() != 3)
        throw InputError("the record is damaged: a centre is not three numbers");
      r.patches.centres.push_back({ RecordFinite(c[k][0], "a centre"),
        RecordFinite(c[k][1], "a centre"),
        RecordFinite(c[k][2], "a centre") });
      const double depth = RecordFinite(d[k], "a depth");
      if (!(depth >= 0))
        throw InputError("the record holds impossible values: a negative depth");
      r.patches.depth.push_back(depth);
    }
    const std::vector<long long> at = UnpackIntegers(j.at("samples"), 4, "the samples");
    const std::vector<long long> dir = UnpackIntegers(j.at("normals"), 2, "the normals");
    if (at.size() != dir.size() || at.size() % 3 != 0)
      throw InputError("the record's samples and normals do not match");
    const double unit = r.reference.diagonal / kCoordinateScale;
    r.samples.resize(at.size());
    r.normals.resize(dir.size());
    for (std::size_t i = 0; i < at.size(); ++i)
    {
      r.samples[i] = r.reference.centre[i % 3] + static_cast<double>(at[i]) * unit;
      r.normals[i] = static_cast<double>(dir[i]) / kNormalScale;
    }
    const auto& t = j.at("smoothing");
    if (!t.is_array() || t.size() != std::size(kSmoothingTemplates))
      throw InputError("the record's smoothing templates are not the ones this version reads");
    for (std::size_t k = 0; k < t.size(); ++k)
    {
      const std::vector<long long> moves = UnpackIntegers(t[k].at("moves"), 4, "a template");
      if (RecordCount(t[k].at("iterations"), "an iteration count", 1000) !=
            static_cast<std::size_t>(kSmoothingTemplates[k]) ||
          moves.size() != at.size() / 3)
        throw InputError("the record's smoothing templates do not match its samples");
      std::vector<double> v(moves.size());
      for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = static_cast<double>(moves[i]) * unit;
      r.templates.push_back(std::move(v));
    }
    for (std::size_t i = 0; i + 2 < r.normals.size(); i += 3)
    {
      const double l = std::sqrt(Dot(&r.normals[i], &r.normals[i]));
      if (!(l > 0.5))
        throw InputError("the record holds impossible values: a sample normal is not unit");
      for (int k = 0; k < 3; ++k)
        r.normals[i + static_cast<std::size_t>(k)] /= l;
    }
  }
  catch (const nlohmann::json::exception& e)
  {
    throw InputError(std::string("the record is incomplete: ") + e.what());
  }
  if (r.bits == 0 || !(r.strength > 0 && r.strength <= kSurfacePrivateMaxStrength) ||
      r.vertices == 0 || r.faces == 0)
    throw InputError("the record holds impossible values (bits, strength or size)");
  return r;
}
} // namespace meshmark
