// SPDX-License-Identifier: GPL-3.0-or-later
// The surface-private embedding: patches over the surface, each moved along
// the normals by a smooth bump carrying its bit's sign.
#include "surface_private_detail.h"

#include "attacks/attack_geometry.h"
#include "crypto/keyed_prf.h"
#include "geometry/mesh_geometry.h"
#include "geometry/normal_orientation.h"
#include "mesh/mesh_cleaning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace meshmark
{
using namespace surface_detail;
namespace
{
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

} // namespace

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
} // namespace meshmark
