// SPDX-License-Identifier: GPL-3.0-or-later
// The surface-private patches: centres by farthest-point sampling, a point's
// nearest centre and weight, and the bits the key assigns the patches.
#include "surface_private_detail.h"

#include "crypto/keyed_prf.h"
#include "geometry/mesh_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace meshmark
{
using namespace surface_detail;
namespace surface_detail
{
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

} // namespace surface_detail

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

} // namespace meshmark
