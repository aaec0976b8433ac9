// SPDX-License-Identifier: GPL-3.0-or-later
#include "surface_private.h"

#include "attack_geometry.h"
#include "keyed_prf.h"
#include "mesh_geometry.h"
#include "normal_orientation.h"
#include "owner_record.h"
#include "text.h"
#include "triangle_bvh.h"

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
constexpr int kVersion = 1;
constexpr const char* kMacPurpose = "surface-record-mac";
constexpr const char* kWhat = "a surface-private record";
constexpr double kCoordinateScale = 16777216.0; // 2^24 per diagonal
constexpr double kNormalScale = 32767.0;
constexpr std::size_t kMaxPatches = 65536;
constexpr std::size_t kBlock = 4096; // vertices per block of the parallel loops
constexpr std::size_t kMinPatchVertices = 32;

// Unit, area-weighted vertex normals of a consistently oriented mesh (zero
// where the incident faces cancel or have no area).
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

// Nearest centre of x (lowest index among equally near ones; -1 with no
// centre) and its squared distance.
std::pair<int, double> NearestCentre(const SurfacePatches& p, const double* x)
{
  int best = -1;
  double b2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.centres.size(); ++k)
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

// Nearest centre of x and the distance h to the nearest bisector plane
// with another centre.
std::pair<int, double> NearestAndBisector(const SurfacePatches& p, const double* x)
{
  const std::size_t n = p.centres.size();
  const auto [best, b2] = NearestCentre(p, x);
  double h = std::numeric_limits<double>::infinity();
  if (best < 0)
    return { best, 0.0 };
  const double* cp = p.centres[static_cast<std::size_t>(best)].data();
  for (std::size_t k = 0; k < n; ++k)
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

PatchWeight WeightAt(const SurfacePatches& p, const double* x)
{
  const auto [patch, h] = NearestAndBisector(p, x);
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
    { "encoding", "base64 little-endian int32 (normals int16)" },
    { "samples", PackIntegers(at, 4) },
    { "normals", PackIntegers(dir, 2) },
    { "smoothing", templates },
    { "registration", RegistrationReferenceJson(r.reference) } };
  return WriteSignedRecord(body, key, kMacPurpose);
}

std::string ResignSurfaceRecord(const std::string& text, const std::string& key)
{
  return ResignRecord(text, key, kFormat, kVersion, kMacPurpose, kWhat);
}

SurfacePrivateRecord ReadSurfaceRecord(const std::string& text, const std::string& key)
{
  const nlohmann::json j = ReadSignedRecord(text, key, kFormat, kVersion, kMacPurpose, kWhat);
  SurfacePrivateRecord r;
  try
  {
    r.bits = RecordCount(j.at("bits"), "bits", 4096);
    r.strength = RecordFinite(j.at("strength"), "the strength");
    r.vertices = RecordCount(j.at("mesh").at("vertices"), "the vertex count", 1ULL << 40);
    r.faces = RecordCount(j.at("mesh").at("faces"), "the face count", 1ULL << 40);
    r.reference = ParseRegistrationReference(j.at("registration"));
    CheckRegistrationReference(r.reference);
    const auto& c = j.at("centres");
    const auto& d = j.at("depths");
    if (!c.is_array() || !d.is_array() || c.size() != d.size() || c.size() < r.bits ||
        c.size() > kMaxPatches)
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
  // Fewer replicas on a small mesh: a patch keeps kMinPatchVertices or more.
  const std::size_t nv = m.num_vertices;
  const std::size_t replicas =
    std::max<std::size_t>(1, std::min(o.replicas, nv / (bits.size() * kMinPatchVertices)));
  const std::size_t P = bits.size() * replicas;
  if (m.num_faces == 0)
    throw InputError("surface-private: the mesh has no faces");
  if (P > kMaxPatches)
    throw std::invalid_argument("surface-private: too many patches (bits x replicas)");
  if (nv < 4 * P)
    throw InputError("surface-private: " + std::to_string(nv) + " vertices are too few for " +
                     std::to_string(P) + " patches (bits x replicas) of 4 vertices or more");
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
  const std::size_t blocks = (nv + kBlock - 1) / kBlock;
  std::vector<double> h(nv, 0.0);
  r.patch_of.assign(nv, -1);
  o.parallel(0,
    blocks,
    [&](std::size_t b0, std::size_t b1)
    {
      for (std::size_t v = b0 * kBlock; v < std::min(nv, b1 * kBlock); ++v)
      {
        const auto [p, d] = NearestAndBisector(patches, &m.xyz[3 * v]);
        r.patch_of[v] = p;
        h[v] = d;
      }
    });
  for (std::size_t v = 0; v < nv; ++v)
    patches.depth[static_cast<std::size_t>(r.patch_of[v])] =
      std::max(patches.depth[static_cast<std::size_t>(r.patch_of[v])], h[v]);

  const PatchBits pb = SurfacePatchBits(key, P, bits.size());
  const double a = o.strength / 100 * diagonal;
  r.xyz.assign(m.xyz, m.xyz + 3 * nv);
  r.bump.assign(nv, 0.0);
  std::vector<std::size_t> members(P, 0), kept(P, 0);
  for (std::size_t v = 0; v < nv; ++v)
    ++members[static_cast<std::size_t>(r.patch_of[v])];
  std::vector<std::size_t> seen(P, 0), sampled;
  for (std::size_t v = 0; v < nv; ++v)
  {
    const auto p = static_cast<std::size_t>(r.patch_of[v]);
    const double* n = &normal[3 * v];
    const bool hasNormal = Dot(n, n) > 0;
    if (hasNormal && patches.depth[p] > 0)
    {
      const double bump =
        a * pb.sign[p] * (bits[pb.bit[p]] ? 1.0 : -1.0) * Smooth(h[v] / patches.depth[p]);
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
  const std::size_t P = rec.patches.centres.size(), N = rec.bits;
  const PatchBits pb = SurfacePatchBits(key, P, N);
  SurfacePrivateReading out;
  out.soft.assign(N, 0.0);
  const std::size_t nv = posed.num_vertices;
  out.patch_of.assign(nv, -1);
  parallel(0,
    (nv + kBlock - 1) / kBlock,
    [&](std::size_t b0, std::size_t b1)
    {
      for (std::size_t v = b0 * kBlock; v < std::min(nv, b1 * kBlock); ++v)
        out.patch_of[v] = NearestCentre(rec.patches, &posed.xyz[3 * v]).first;
    });
  if (posed.num_faces == 0)
    return out;
  const TriangleBvh bvh(posed);
  const std::size_t S = rec.samples.size() / 3;
  std::vector<PatchWeight> w(S);
  std::vector<double> d(S, std::numeric_limits<double>::quiet_NaN());
  parallel(0,
    (S + kBlock - 1) / kBlock,
    [&](std::size_t b0, std::size_t b1)
    {
      for (std::size_t j = b0 * kBlock; j < std::min(S, b1 * kBlock); ++j)
      {
        w[j] = WeightAt(rec.patches, &rec.samples[3 * j]);
        const LineHit hit = bvh.NearestOnLine(&rec.samples[3 * j], &rec.normals[3 * j], max_offset);
        if (hit.face >= 0)
          d[j] = hit.t;
      }
    });
  // Per patch, the least squares d = c + beta w + sum gamma_t template_t
  // over its samples met.
  constexpr int K = 2 + static_cast<int>(std::size(kSmoothingTemplates));
  using Mat = Eigen::Matrix<double, K, K>;
  using Vec = Eigen::Matrix<double, K, 1>;
  std::vector<Mat> A(P, Mat::Zero());
  std::vector<Vec> b(P, Vec::Zero());
  std::vector<double> dd(P, 0.0), n(P, 0.0);
  const bool templated = rec.templates.size() == std::size(kSmoothingTemplates);
  for (std::size_t j = 0; j < S; ++j)
  {
    if (!std::isfinite(d[j]) || w[j].patch < 0)
      continue;
    ++out.samples_met;
    const auto p = static_cast<std::size_t>(w[j].patch);
    Vec x;
    x(0) = 1;
    x(1) = w[j].weight;
    for (int t = 0; t + 2 < K; ++t)
      x(t + 2) = templated ? rec.templates[static_cast<std::size_t>(t)][j] : 0.0;
    A[p] += x * x.transpose();
    b[p] += x * d[j];
    dd[p] += d[j] * d[j];
    n[p] += 1;
  }
  const double a = rec.strength / 100 * rec.reference.diagonal;
  const double floor2 = 0.05 * a * 0.05 * a;
  std::vector<double> num(N, 0.0), den(N, 0.0);
  for (std::size_t p = 0; p < P; ++p)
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
    const Vec xs = ldlt.solve(scale.asDiagonal() * b[p]);
    const Mat inv = ldlt.solve(Mat::Identity());
    const double varUnit = inv(1, 1) * scale(1) * scale(1); // of beta, per unit residual variance
    if (!(varUnit > 0) || !(1 / varUnit > 1e-3 * n[p]))
      continue;
    const Vec x = scale.asDiagonal() * xs;
    const double beta = x(1);
    const double rss = std::max(0.0, dd[p] - x.dot(b[p]));
    const double weight = 1 / varUnit / (rss / (n[p] - K) + floor2);
    num[pb.bit[p]] += pb.sign[p] * beta * weight;
    den[pb.bit[p]] += weight;
    ++out.patches_read;
  }
  for (std::size_t i = 0; i < N; ++i)
    if (den[i] > 0)
      out.soft[i] = num[i] / den[i] / a;
  return out;
}
} // namespace meshmark
