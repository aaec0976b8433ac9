// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_private.h"

#include "attacks/attack_geometry.h"
#include "crypto/keyed_prf.h"
#include "formats/text.h"
#include "geometry/mesh_geometry.h"
#include "geometry/normal_orientation.h"
#include "geometry/triangle_bvh.h"
#include "mesh/mesh_cleaning.h"
#include "records/owner_record.h"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace meshmark
{
namespace
{
constexpr const char* kFormat = "meshmark-surface-private-record";
constexpr int kVersion = 2; // 1: one layer, a plain key permutation of the patches
constexpr const char* kMacPurpose = "surface-record-mac";
constexpr const char* kWhat = "a surface-private record";
constexpr double kCoordinateScale = 16777216.0; // 2^24 per diagonal
constexpr double kNormalScale = 32767.0;
constexpr std::size_t kMaxPatches = 65536;
constexpr std::size_t kBlock = 4096; // vertices per block of the parallel loops
constexpr std::size_t kMinPatchVertices = 32;
// The joint fit of layered patches solves for the patches of every layer
// but the first at once (a dense system): at most this many.
constexpr std::size_t kMaxSharedUnknowns = 4096;
// Candidates the spread assignment weighs per choice (in key order).
constexpr std::size_t kSpreadCandidates = 1024;

// Unit, area-weighted vertex normals of a consistently oriented mesh (zero
// where the incident faces cancel or have no area). Coincident vertices
// (the split seams of a mesh in pieces) share one normal, the sum of their
// faces' oriented as the first of them: they move as one and the seam stays
// closed.
std::vector<double> VertexNormals(const TriMeshView& m)
{
  std::vector<double> area;
  const std::vector<double> fn = UnitFaceNormals(m, &area);
  std::vector<double> n(3 * m.num_vertices, 0.0);
  for (std::size_t f = 0; f < m.num_faces; ++f)
    for (int c = 0; c < 3; ++c)
    {
      const auto v = static_cast<std::size_t>(m.tri[3 * f + static_cast<std::size_t>(c)]);
      for (int k = 0; k < 3; ++k)
        n[3 * v + static_cast<std::size_t>(k)] += area[f] * fn[3 * f + static_cast<std::size_t>(k)];
    }
  std::size_t merged = 0;
  const std::vector<Index> rep = CoincidentRepresentatives(m.xyz, m.num_vertices, 0, &merged);
  if (merged > 0)
  {
    std::vector<double> sum(n);
    for (std::size_t v = 0; v < m.num_vertices; ++v)
    {
      const auto r = static_cast<std::size_t>(rep[v]);
      if (r == v)
        continue;
      const double s = Dot(&n[3 * v], &n[3 * r]) < 0 ? -1.0 : 1.0;
      for (std::size_t k = 0; k < 3; ++k)
        sum[3 * r + k] += s * n[3 * v + k];
    }
    for (std::size_t v = 0; v < m.num_vertices; ++v)
      for (std::size_t k = 0; k < 3; ++k)
        n[3 * v + k] = sum[3 * static_cast<std::size_t>(rep[v]) + k];
  }
  for (std::size_t v = 0; v < m.num_vertices; ++v)
  {
    const double l = std::sqrt(Dot(&n[3 * v], &n[3 * v]));
    for (int k = 0; k < 3; ++k)
      n[3 * v + static_cast<std::size_t>(k)] =
        l > 0 ? n[3 * v + static_cast<std::size_t>(k)] / l : 0.0;
  }
  return n;
}

// Farthest-point sampling of `count` vertices from `start`: each next
// centre is the vertex farthest from those chosen (the lowest index among
// equally far ones). Blocks of vertices run in parallel; their maxima are
// combined in block order, so the result does not depend on the threads.
std::vector<std::array<double, 3>> FarthestPoints(const TriMeshView& m,
  std::size_t start,
  std::size_t count,
  const ParallelFor& parallel)
{
  const std::size_t nv = m.num_vertices, blocks = (nv + kBlock - 1) / kBlock;
  std::vector<double> d2(nv, std::numeric_limits<double>::infinity());
  std::vector<std::pair<double, std::size_t>> best(blocks);
  std::vector<std::array<double, 3>> centres;
  std::size_t next = start;
  while (centres.size() < count)
  {
    const std::array<double, 3> c{ m.xyz[3 * next], m.xyz[3 * next + 1], m.xyz[3 * next + 2] };
    centres.push_back(c);
    parallel(0,
      blocks,
      [&](std::size_t b0, std::size_t b1)
      {
        for (std::size_t b = b0; b < b1; ++b)
        {
          std::pair<double, std::size_t> top{ -1.0, 0 };
          for (std::size_t v = b * kBlock; v < std::min(nv, (b + 1) * kBlock); ++v)
          {
            const double d = Dist2(&m.xyz[3 * v], c.data());
            if (d < d2[v])
              d2[v] = d;
            if (d2[v] > top.first)
              top = { d2[v], v };
          }
          best[b] = top;
        }
      });
    std::pair<double, std::size_t> top{ -1.0, 0 };
    for (const auto& b : best)
      if (b.first > top.first)
        top = b;
    if (centres.size() < count && !(top.first > 0))
      throw InputError("surface-private: the mesh has fewer distinct points than the " +
                       std::to_string(count) + " patches asked for (bits x replicas)");
    next = top.second;
  }
  return centres;
}

// The centres of a layer: [first, last).
std::pair<std::size_t, std::size_t> LayerRange(const SurfacePatches& p, std::size_t layer)
{
  const std::size_t n = p.layers > 0 ? p.centres.size() / p.layers : 0;
  return { layer * n, (layer + 1) * n };
}

// Nearest centre of x in a layer (lowest index among equally near ones; -1
// with no centre) and its squared distance.
std::pair<int, double> NearestCentre(const SurfacePatches& p, const double* x, std::size_t layer)
{
  int best = -1;
  double b2 = std::numeric_limits<double>::infinity();
  const auto [first, last] = LayerRange(p, layer);
  for (std::size_t k = first; k < last; ++k)
  {
    const double d = Dist2(x, p.centres[k].data());
    if (d < b2)
    {
      b2 = d;
      best = static_cast<int>(k);
    }
  }
  return { best, b2 };
}

// Nearest centre of x in a layer and the distance h to the nearest
// bisector plane with another centre of the layer.
std::pair<int, double> NearestAndBisector(const SurfacePatches& p,
  const double* x,
  std::size_t layer)
{
  const auto [best, b2] = NearestCentre(p, x, layer);
  double h = std::numeric_limits<double>::infinity();
  if (best < 0)
    return { best, 0.0 };
  const double* cp = p.centres[static_cast<std::size_t>(best)].data();
  const auto [first, last] = LayerRange(p, layer);
  for (std::size_t k = first; k < last; ++k)
  {
    if (static_cast<int>(k) == best)
      continue;
    const double* cq = p.centres[k].data();
    const double sep = std::sqrt(Dist2(cp, cq));
    if (!(sep > 0))
      continue;
    const double dq2 = Dist2(x, cq);
    h = std::min(h, (dq2 - b2) / (2 * sep));
  }
  return { best, std::isfinite(h) ? std::max(h, 0.0) : 0.0 };
}

double Smooth(double u)
{
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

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

PatchWeight WeightAt(const SurfacePatches& p, const double* x, std::size_t layer)
{
  const auto [patch, h] = NearestAndBisector(p, x, layer);
  PatchWeight w;
  w.patch = patch;
  if (patch >= 0 && p.depth[static_cast<std::size_t>(patch)] > 0)
    w.weight = Smooth(h / p.depth[static_cast<std::size_t>(patch)]);
  return w;
}

PatchBits SurfacePatchBits(const std::string& key, std::size_t patches, std::size_t bits)
{
  if (bits == 0 || patches < bits)
    throw std::invalid_argument("surface-private: at least one patch per bit");
  PatchBits r;
  r.bit.assign(patches, 0);
  const auto perm = KeyedStream(key, "surface-patch-bits").Permutation(patches);
  for (std::size_t k = 0; k < patches; ++k)
    r.bit[perm[k]] = k % bits;
  const auto s = KeyedStream(key, "surface-patch-signs").Bits(patches);
  r.sign.resize(patches);
  for (std::size_t k = 0; k < patches; ++k)
    r.sign[k] = s[k] ? 1.0 : -1.0;
  return r;
}

namespace
{
double CentreDistance(const SurfacePatches& p, std::size_t a, std::size_t b)
{
  return std::sqrt(Dist2(p.centres[a].data(), p.centres[b].data()));
}

// The smallest distance between the patches of one bit.
double Separation(const SurfacePatches& p, const std::vector<std::size_t>& of)
{
  double s = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < of.size(); ++i)
    for (std::size_t j = i + 1; j < of.size(); ++j)
      s = std::min(s, CentreDistance(p, of[i], of[j]));
  return s;
}
} // namespace

PatchBits SpreadPatchBits(const std::string& key, const SurfacePatches& p, std::size_t bits)
{
  const std::size_t P = p.centres.size(), L = p.layers;
  if (bits == 0 || L == 0 || P % L != 0 || (P / L) % bits != 0 || P / L < bits)
    throw std::invalid_argument("surface-private: a layer's patches must be a multiple of the "
                                "bits");
  const std::size_t Pl = P / L, perLayer = Pl / bits, rounds = L * perLayer;
  const std::vector<std::size_t> order = KeyedStream(key, "surface-spread-bits").Permutation(bits);
  const std::vector<std::size_t> perm = KeyedStream(key, "surface-spread-patches").Permutation(P);
  // Each layer's patches in key order: candidates are taken in this order,
  // at most kSpreadCandidates per choice (exact up to that many per layer).
  std::vector<std::vector<std::size_t>> byRank(L);
  for (std::size_t k = 0; k < P; ++k)
    byRank[perm[k] / Pl].push_back(perm[k]);
  std::vector<std::vector<std::size_t>> of(bits);
  std::vector<char> taken(P, 0);
  for (std::size_t r = 0; r < rounds; ++r)
  {
    const std::vector<std::size_t>& layer = byRank[r / perLayer];
    for (const std::size_t b : order)
    {
      // The free patch of the layer farthest from the bit's others (the
      // first round: the key's first free one); ties by key rank.
      std::size_t best = P, seen = 0;
      double bestSep = -1;
      for (std::size_t i = 0; i < layer.size() && seen < kSpreadCandidates; ++i)
      {
        const std::size_t q = layer[i];
        if (taken[q])
          continue;
        ++seen;
        double sep = std::numeric_limits<double>::infinity();
        for (const std::size_t o : of[b])
          sep = std::min(sep, CentreDistance(p, q, o));
        if (sep > bestSep)
        {
          best = q;
          bestSep = sep;
        }
      }
      taken[best] = 1;
      of[b].push_back(best);
    }
  }
  std::vector<std::size_t> bitOf(P, 0);
  for (std::size_t b = 0; b < bits; ++b)
    for (const std::size_t q : of[b])
      bitOf[q] = b;
  // Swaps within a layer between a patch of the worst-spread bit and one of
  // another bit, while the smaller of the two bits' separations rises above
  // the worst (at most 4 N swaps).
  for (std::size_t iter = 0; rounds > 1 && iter < 4 * bits; ++iter)
  {
    std::size_t worst = order[0];
    double worstSep = Separation(p, of[worst]);
    for (const std::size_t b : order)
    {
      const double sep = Separation(p, of[b]);
      if (sep < worstSep)
      {
        worst = b;
        worstSep = sep;
      }
    }
    double gain = worstSep;
    std::size_t swapSlot = 0, swapWith = P;
    for (std::size_t slot = 0; slot < of[worst].size(); ++slot)
    {
      const std::size_t x = of[worst][slot];
      const std::vector<std::size_t>& layer = byRank[x / Pl];
      for (std::size_t i = 0; i < layer.size() && i < kSpreadCandidates; ++i)
      {
        const std::size_t y = layer[i], other = bitOf[y];
        if (other == worst)
          continue;
        std::vector<std::size_t> mine = of[worst], theirs = of[other];
        mine[slot] = y;
        *std::find(theirs.begin(), theirs.end(), y) = x;
        const double sep = std::min(Separation(p, mine), Separation(p, theirs));
        if (sep > gain) // the first in key order among equals
        {
          gain = sep;
          swapSlot = slot;
          swapWith = y;
        }
      }
    }
    if (swapWith == P)
      break;
    const std::size_t x = of[worst][swapSlot], other = bitOf[swapWith];
    of[worst][swapSlot] = swapWith;
    *std::find(of[other].begin(), of[other].end(), swapWith) = x;
    bitOf[swapWith] = worst;
    bitOf[x] = other;
  }
  PatchBits r;
  r.bit = std::move(bitOf);
  const auto s = KeyedStream(key, "surface-patch-signs").Bits(P);
  r.sign.resize(P);
  for (std::size_t k = 0; k < P; ++k)
    r.sign[k] = s[k] ? 1.0 : -1.0;
  return r;
}

double ReplicaSeparation(const SurfacePatches& p, const PatchBits& pb, std::size_t bit)
{
  std::vector<std::size_t> of;
  for (std::size_t q = 0; q < pb.bit.size(); ++q)
    if (pb.bit[q] == bit)
      of.push_back(q);
  return Separation(p, of);
}

namespace
{
PatchBits RecordPatchBits(const SurfacePrivateRecord& rec, const std::string& key)
{
  return rec.version == 1 ? SurfacePatchBits(key, rec.patches.centres.size(), rec.bits)
                          : SpreadPatchBits(key, rec.patches, rec.bits);
}
} // namespace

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

SurfacePrivateEmbedResult SurfacePrivateEmbed(const TriMeshView& m,
  const std::vector<std::uint8_t>& bits,
  const std::string& key,
  const SurfacePrivateOptions& o)
{
  if (bits.empty())
    throw std::invalid_argument("surface-private: no bits");
  if (!(o.strength > 0 && o.strength <= kSurfacePrivateMaxStrength))
    throw std::invalid_argument("surface-private: the strength must lie in (0, 5] % of the "
                                "diagonal");
  if (o.replicas < 1 || o.replicas > 64 || o.samples < 4)
    throw std::invalid_argument("surface-private: 1 to 64 replicas, at least 4 samples");
  // On a mesh too small for R N patches of kMinPatchVertices or more: R
  // layers of N patches.
  const std::size_t nv = m.num_vertices;
  const bool fits = nv / (bits.size() * kMinPatchVertices) >= o.replicas;
  const std::size_t L = fits ? 1 : o.replicas;
  const std::size_t Pl = bits.size() * (fits ? o.replicas : 1), P = L * Pl;
  if (m.num_faces == 0)
    throw InputError("surface-private: the mesh has no faces");
  if (P > kMaxPatches || (L > 1 && P - Pl > kMaxSharedUnknowns))
    throw std::invalid_argument("surface-private: too many patches (bits x replicas)");
  if (nv < 4 * Pl)
    throw InputError("surface-private: " + std::to_string(nv) + " vertices are too few for " +
                     std::to_string(Pl) + " patches of 4 vertices or more");
  SurfacePrivateEmbedResult r;
  const OrientationResult orient = OrientByConnectivity(m);
  const TriMeshView oriented{ m.xyz, nv, orient.tri.data(), m.num_faces };
  const std::vector<double> normal = VertexNormals(oriented);
  const double diagonal = BoundingBoxDiagonal(m.xyz, nv);
  if (!(diagonal > 0))
    throw InputError("surface-private: the mesh has no extent");

  SurfacePatches& patches = r.record.patches;
  const std::size_t start = KeyedStream(key, "surface-patch-start").NextBelow(nv);
  patches.centres = FarthestPoints(m, start, P, o.parallel);
  patches.depth.assign(P, 0.0);
  patches.layers = L;
  const std::size_t blocks = (nv + kBlock - 1) / kBlock;
  // Per layer and vertex: its patch and its distance to the patch border.
  std::vector<int> patchOf(L * nv, -1);
  std::vector<double> h(L * nv, 0.0);
  o.parallel(0,
    blocks,
    [&](std::size_t b0, std::size_t b1)
    {
      for (std::size_t l = 0; l < L; ++l)
        for (std::size_t v = b0 * kBlock; v < std::min(nv, b1 * kBlock); ++v)
        {
          const auto [p, d] = NearestAndBisector(patches, &m.xyz[3 * v], l);
          patchOf[l * nv + v] = p;
          h[l * nv + v] = d;
        }
    });
  for (std::size_t i = 0; i < L * nv; ++i)
    patches.depth[static_cast<std::size_t>(patchOf[i])] =
      std::max(patches.depth[static_cast<std::size_t>(patchOf[i])], h[i]);
  r.patch_of.assign(patchOf.begin(), patchOf.begin() + static_cast<std::ptrdiff_t>(nv));

  const PatchBits pb = SpreadPatchBits(key, patches, bits.size());
  const double a = o.strength / 100 * diagonal / std::sqrt(static_cast<double>(L));
  r.xyz.assign(m.xyz, m.xyz + 3 * nv);
  r.bump.assign(nv, 0.0);
  std::vector<std::size_t> members(Pl, 0), kept(Pl, 0);
  for (std::size_t v = 0; v < nv; ++v)
    ++members[static_cast<std::size_t>(r.patch_of[v])];
  std::vector<std::size_t> seen(Pl, 0), sampled;
  for (std::size_t v = 0; v < nv; ++v)
  {
    const auto p = static_cast<std::size_t>(r.patch_of[v]);
    const double* n = &normal[3 * v];
    const bool hasNormal = Dot(n, n) > 0;
    if (hasNormal)
    {
      double bump = 0;
      for (std::size_t l = 0; l < L; ++l)
      {
        const auto q = static_cast<std::size_t>(patchOf[l * nv + v]);
        if (patches.depth[q] > 0)
          bump += a * pb.sign[q] * (bits[pb.bit[q]] ? 1.0 : -1.0) *
                  Smooth(h[l * nv + v] / patches.depth[q]);
      }
      r.bump[v] = bump;
      for (int k = 0; k < 3; ++k)
        r.xyz[3 * v + static_cast<std::size_t>(k)] += bump * n[k];
    }
    // Every stride-th member of the patch is a sample (at most o.samples).
    const std::size_t stride = (members[p] + o.samples - 1) / o.samples;
    if (hasNormal && seen[p] % stride == 0 && kept[p] < o.samples)
    {
      ++kept[p];
      sampled.push_back(v);
      r.record.samples.insert(r.record.samples.end(), m.xyz + 3 * v, m.xyz + 3 * v + 3);
      r.record.normals.insert(r.record.normals.end(), n, n + 3);
    }
    ++seen[p];
  }
  for (const int k : kSmoothingTemplates)
  {
    std::vector<double> smooth(m.xyz, m.xyz + 3 * nv);
    LaplacianSmooth(smooth.data(), m, 0.1, k);
    std::vector<double> t(sampled.size());
    for (std::size_t i = 0; i < sampled.size(); ++i)
    {
      const std::size_t v = sampled[i];
      const double mv[3] = { smooth[3 * v] - m.xyz[3 * v],
        smooth[3 * v + 1] - m.xyz[3 * v + 1],
        smooth[3 * v + 2] - m.xyz[3 * v + 2] };
      t[i] = Dot(mv, &normal[3 * v]);
    }
    r.record.templates.push_back(std::move(t));
  }
  // The patches a reading can fit on the unattacked copy: a first-layer
  // patch with 2 K samples or more, another layer's with as many in such
  // patches where its weight is positive.
  {
    constexpr std::size_t kFit = 2 * (2 + std::size(kSmoothingTemplates));
    std::vector<std::size_t> count(P, 0);
    for (const std::size_t v : sampled)
      ++count[static_cast<std::size_t>(patchOf[v])];
    std::vector<std::size_t> shared(P, 0);
    for (const std::size_t v : sampled)
      if (count[static_cast<std::size_t>(patchOf[v])] >= kFit)
        for (std::size_t l = 1; l < L; ++l)
          if (h[l * nv + v] > 0)
            ++shared[static_cast<std::size_t>(patchOf[l * nv + v])];
    std::vector<char> readable(bits.size(), 0);
    for (std::size_t q = 0; q < P; ++q)
      if ((q < Pl ? count[q] : shared[q]) >= kFit)
        readable[pb.bit[q]] = 1;
    r.unreadable_bits = static_cast<std::size_t>(std::count(readable.begin(), readable.end(), 0));
  }
  r.record.bits = bits.size();
  r.record.strength = o.strength;
  r.record.vertices = nv;
  r.record.faces = m.num_faces;
  return r;
}

SurfacePrivateReading SurfacePrivateRead(const TriMeshView& posed,
  const SurfacePrivateRecord& rec,
  const std::string& key,
  double max_offset,
  const ParallelFor& parallel)
{
  const std::size_t P = rec.patches.centres.size(), N = rec.bits, L = rec.patches.layers;
  const std::size_t Pl = P / L, Q = P - Pl; // first-layer patches, shared unknowns
  const PatchBits pb = RecordPatchBits(rec, key);
  SurfacePrivateReading out;
  out.soft.assign(N, 0.0);
  const std::size_t nv = posed.num_vertices;
  out.patch_of.assign(nv, -1);
  parallel(0,
    (nv + kBlock - 1) / kBlock,
    [&](std::size_t b0, std::size_t b1)
    {
      for (std::size_t v = b0 * kBlock; v < std::min(nv, b1 * kBlock); ++v)
        out.patch_of[v] = NearestCentre(rec.patches, &posed.xyz[3 * v], 0).first;
    });
  if (posed.num_faces == 0)
    return out;
  const TriangleBvh bvh(posed);
  const std::size_t S = rec.samples.size() / 3;
  std::vector<PatchWeight> w(L * S); // per layer and sample
  std::vector<double> d(S, std::numeric_limits<double>::quiet_NaN());
  parallel(0,
    (S + kBlock - 1) / kBlock,
    [&](std::size_t b0, std::size_t b1)
    {
      for (std::size_t j = b0 * kBlock; j < std::min(S, b1 * kBlock); ++j)
      {
        for (std::size_t l = 0; l < L; ++l)
          w[l * S + j] = WeightAt(rec.patches, &rec.samples[3 * j], l);
        const LineHit hit = bvh.NearestOnLine(&rec.samples[3 * j], &rec.normals[3 * j], max_offset);
        if (hit.face >= 0)
          d[j] = hit.t;
      }
    });
  // Per first-layer patch, the least squares d = c + beta w + sum gamma_t
  // template_t over its samples met (with layers, plus the shared betas of
  // the other layers' patches times their weights).
  constexpr int K = 2 + static_cast<int>(std::size(kSmoothingTemplates));
  using Mat = Eigen::Matrix<double, K, K>;
  using Vec = Eigen::Matrix<double, K, 1>;
  std::vector<Mat> A(Pl, Mat::Zero());
  std::vector<Vec> b(Pl, Vec::Zero());
  std::vector<double> dd(Pl, 0.0), n(Pl, 0.0);
  const bool templated = rec.templates.size() == std::size(kSmoothingTemplates);
  auto row = [&](std::size_t j)
  {
    Vec x;
    x(0) = 1;
    x(1) = w[j].weight;
    for (int t = 0; t + 2 < K; ++t)
      x(t + 2) = templated ? rec.templates[static_cast<std::size_t>(t)][j] : 0.0;
    return x;
  };
  auto used = [&](std::size_t j) { return std::isfinite(d[j]) && w[j].patch >= 0; };
  for (std::size_t j = 0; j < S; ++j)
  {
    if (!used(j))
      continue;
    ++out.samples_met;
    const auto p = static_cast<std::size_t>(w[j].patch);
    const Vec x = row(j);
    A[p] += x * x.transpose();
    b[p] += x * d[j];
    dd[p] += d[j] * d[j];
    n[p] += 1;
  }
  const double a = rec.strength / 100 * rec.reference.diagonal / std::sqrt(static_cast<double>(L));
  const double floor2 = 0.05 * a * 0.05 * a;
  // The patches that can be fitted, with the inverse of their normal matrix.
  std::vector<char> fitted(Pl, 0);
  std::vector<Mat> Ainv(Pl, Mat::Zero());
  for (std::size_t p = 0; p < Pl; ++p)
  {
    if (n[p] < 2 * K)
      continue;
    // Scale the columns so that the solve is well conditioned whatever the
    // units; a template column that is all zero is left out.
    Vec scale;
    for (int k = 0; k < K; ++k)
      scale(k) = A[p](k, k) > 0 ? 1 / std::sqrt(A[p](k, k)) : 0.0;
    Mat As = scale.asDiagonal() * A[p] * scale.asDiagonal();
    for (int k = 0; k < K; ++k)
      if (scale(k) == 0)
        As(k, k) = 1;
    const Eigen::LDLT<Mat> ldlt(As);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-9))
      continue;
    Ainv[p] = scale.asDiagonal() * ldlt.solve(Mat::Identity()) * scale.asDiagonal();
    fitted[p] = 1;
  }
  // The other layers' betas: the normal equations of the joint fit with
  // every fitted patch's own unknowns eliminated (a Schur complement).
  Eigen::VectorXd shared = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(Q));
  Eigen::VectorXd sharedVarUnit = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(Q));
  std::vector<double> sharedCount(Q, 0.0);
  if (L > 1)
  {
    Eigen::MatrixXd Sm =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(Q), static_cast<Eigen::Index>(Q));
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(Q));
    // Per fitted patch, its cross terms with the shared unknowns it meets.
    std::vector<std::vector<std::pair<std::size_t, Vec>>> cross(Pl);
    for (std::size_t j = 0; j < S; ++j)
    {
      if (!used(j) || !fitted[static_cast<std::size_t>(w[j].patch)])
        continue;
      const auto p = static_cast<std::size_t>(w[j].patch);
      const Vec x = row(j);
      for (std::size_t l = 1; l < L; ++l)
      {
        const PatchWeight& u = w[l * S + j];
        if (u.patch < 0 || !(u.weight > 0))
          continue;
        const std::size_t qa = static_cast<std::size_t>(u.patch) - Pl;
        sharedCount[qa] += 1;
        rhs(static_cast<Eigen::Index>(qa)) += u.weight * d[j];
        for (std::size_t m = 1; m < L; ++m)
        {
          const PatchWeight& v = w[m * S + j];
          if (v.patch >= 0 && v.weight > 0)
            Sm(static_cast<Eigen::Index>(qa),
              static_cast<Eigen::Index>(v.patch) - static_cast<Eigen::Index>(Pl)) +=
              u.weight * v.weight;
        }
        auto it = std::find_if(cross[p].begin(),
          cross[p].end(),
          [&](const std::pair<std::size_t, Vec>& e) { return e.first == qa; });
        if (it == cross[p].end())
        {
          cross[p].push_back({ qa, Vec::Zero() });
          it = cross[p].end() - 1;
        }
        it->second += x * u.weight;
      }
    }
    for (std::size_t p = 0; p < Pl; ++p)
      for (const auto& [qa, ba] : cross[p])
      {
        const Vec t = Ainv[p] * ba;
        rhs(static_cast<Eigen::Index>(qa)) -= t.dot(b[p]);
        for (const auto& [qb, bb] : cross[p])
          Sm(static_cast<Eigen::Index>(qa), static_cast<Eigen::Index>(qb)) -= t.dot(bb);
      }
    // Solve for the shared unknowns met by enough samples.
    std::vector<Eigen::Index> keep;
    for (std::size_t q = 0; q < Q; ++q)
      if (sharedCount[q] >= 2 * K &&
          Sm(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q)) > 0)
        keep.push_back(static_cast<Eigen::Index>(q));
    const auto k = static_cast<Eigen::Index>(keep.size());
    if (k > 0)
    {
      Eigen::VectorXd scale(k);
      Eigen::MatrixXd Sk(k, k);
      Eigen::VectorXd rk(k);
      for (Eigen::Index i = 0; i < k; ++i)
        scale(i) =
          1 / std::sqrt(Sm(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(i)]));
      for (Eigen::Index i = 0; i < k; ++i)
      {
        rk(i) = scale(i) * rhs(keep[static_cast<std::size_t>(i)]);
        for (Eigen::Index jj = 0; jj < k; ++jj)
          Sk(i, jj) = scale(i) *
                      Sm(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(jj)]) *
                      scale(jj);
      }
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(Sk);
      if (ldlt.info() == Eigen::Success && ldlt.rcond() > 1e-9)
      {
        const Eigen::VectorXd x = ldlt.solve(rk);
        const Eigen::MatrixXd inv = ldlt.solve(Eigen::MatrixXd::Identity(k, k));
        for (Eigen::Index i = 0; i < k; ++i)
        {
          const Eigen::Index q = keep[static_cast<std::size_t>(i)];
          shared(q) = scale(i) * x(i);
          sharedVarUnit(q) = inv(i, i) * scale(i) * scale(i);
        }
      }
    }
    // Each fitted patch's own unknowns given the shared ones.
    for (std::size_t p = 0; p < Pl; ++p)
      for (const auto& [qa, ba] : cross[p])
        b[p] -= ba * shared(static_cast<Eigen::Index>(qa));
  }
  // Residual variance per fitted patch (with layers: from the residuals).
  std::vector<Vec> theta(Pl, Vec::Zero());
  std::vector<double> rss(Pl, 0.0);
  for (std::size_t p = 0; p < Pl; ++p)
    if (fitted[p])
    {
      theta[p] = Ainv[p] * b[p];
      if (L == 1)
        rss[p] = std::max(0.0, dd[p] - theta[p].dot(b[p]));
    }
  std::vector<double> qVar(Q, 0.0), qW(Q, 0.0);
  if (L > 1)
  {
    for (std::size_t j = 0; j < S; ++j)
    {
      if (!used(j) || !fitted[static_cast<std::size_t>(w[j].patch)])
        continue;
      const auto p = static_cast<std::size_t>(w[j].patch);
      double e = d[j] - row(j).dot(theta[p]);
      for (std::size_t l = 1; l < L; ++l)
        if (w[l * S + j].patch >= 0)
          e -= w[l * S + j].weight * shared(static_cast<Eigen::Index>(w[l * S + j].patch) -
                                            static_cast<Eigen::Index>(Pl));
      rss[p] += e * e;
    }
  }
  std::vector<double> num(N, 0.0), den(N, 0.0);
  for (std::size_t p = 0; p < Pl; ++p)
  {
    if (!fitted[p])
      continue;
    const double varUnit = Ainv[p](1, 1); // of beta, per unit residual variance
    if (!(varUnit > 0) || !(1 / varUnit > 1e-3 * n[p]))
      continue;
    const double var2 = rss[p] / (n[p] - K);
    const double weight = 1 / varUnit / (var2 + floor2);
    num[pb.bit[p]] += pb.sign[p] * theta[p](1) * weight;
    den[pb.bit[p]] += weight;
    ++out.patches_read;
  }
  if (L > 1)
  {
    // A shared patch's residual variance: its samples' patches', by weight.
    for (std::size_t j = 0; j < S; ++j)
    {
      if (!used(j) || !fitted[static_cast<std::size_t>(w[j].patch)])
        continue;
      const auto p = static_cast<std::size_t>(w[j].patch);
      for (std::size_t l = 1; l < L; ++l)
      {
        const PatchWeight& u = w[l * S + j];
        if (u.patch < 0 || !(u.weight > 0))
          continue;
        const std::size_t qa = static_cast<std::size_t>(u.patch) - Pl;
        qVar[qa] += u.weight * u.weight * rss[p] / (n[p] - K);
        qW[qa] += u.weight * u.weight;
      }
    }
    for (std::size_t qa = 0; qa < Q; ++qa)
    {
      const double varUnit = sharedVarUnit(static_cast<Eigen::Index>(qa));
      if (!(varUnit > 0) || !(1 / varUnit > 1e-3 * sharedCount[qa]) || !(qW[qa] > 0))
        continue;
      const double weight = 1 / varUnit / (qVar[qa] / qW[qa] + floor2);
      const std::size_t q = qa + Pl;
      num[pb.bit[q]] += pb.sign[q] * shared(static_cast<Eigen::Index>(qa)) * weight;
      den[pb.bit[q]] += weight;
      ++out.patches_read;
    }
  }
  for (std::size_t i = 0; i < N; ++i)
    if (den[i] > 0)
      out.soft[i] = num[i] / den[i] / a;
  return out;
}
} // namespace meshmark
