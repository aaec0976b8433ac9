// SPDX-License-Identifier: GPL-3.0-or-later
#include "attacks/attack_geometry.h"

#include "crypto/keyed_prf.h"
#include "mesh/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace meshmark
{
void LaplacianSmooth(double* xyz, const TriMeshView& m, double lambda, int iterations)
{
  const VertexAdjacency adj = BuildVertexAdjacency(m);
  std::vector<double> next(3 * m.num_vertices);
  for (int it = 0; it < iterations; ++it)
  {
    for (std::size_t v = 0; v < m.num_vertices; ++v)
    {
      const std::size_t deg = adj.start[v + 1] - adj.start[v];
      for (int c = 0; c < 3; ++c)
      {
        double mean = 0;
        for (std::size_t e = adj.start[v]; e < adj.start[v + 1]; ++e)
          mean += xyz[3 * static_cast<std::size_t>(adj.neighbours[e]) + c];
        next[3 * v + c] =
          deg ? xyz[3 * v + c] + lambda * (mean / static_cast<double>(deg) - xyz[3 * v + c])
              : xyz[3 * v + c];
      }
    }
    std::copy(next.begin(), next.end(), xyz);
  }
}

void Quantize(double* xyz, std::size_t n, int bits)
{
  if (n == 0)
    return;
  const double cells = std::ldexp(1.0, bits);
  for (int c = 0; c < 3; ++c)
  {
    double lo = xyz[c], hi = xyz[c];
    for (std::size_t i = 1; i < n; ++i)
    {
      lo = std::min(lo, xyz[3 * i + c]);
      hi = std::max(hi, xyz[3 * i + c]);
    }
    const double step = (hi - lo) / cells;
    if (!(step > 0))
      continue;
    for (std::size_t i = 0; i < n; ++i)
      xyz[3 * i + c] = lo + std::round((xyz[3 * i + c] - lo) / step) * step;
  }
}

TriMesh CropByPlane(const TriMeshView& m, double percent, std::uint64_t seed)
{
  const auto nrm = KeyedStream(SeedKey(seed), "attack-crop").NextUnitVector();
  std::vector<double> h(m.num_vertices);
  for (std::size_t i = 0; i < m.num_vertices; ++i)
    h[i] = nrm[0] * m.xyz[3 * i] + nrm[1] * m.xyz[3 * i + 1] + nrm[2] * m.xyz[3 * i + 2];
  // Remove the `percent` % of vertices with the largest height.
  const std::size_t removeCount =
    static_cast<std::size_t>(std::llround(percent / 100.0 * static_cast<double>(m.num_vertices)));
  std::vector<std::size_t> order(m.num_vertices);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(
    order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return h[a] > h[b]; });
  std::vector<bool> removed(m.num_vertices, false);
  for (std::size_t k = 0; k < removeCount && k < order.size(); ++k)
    removed[order[k]] = true;
  std::vector<Index> newIndex(m.num_vertices, -1);
  TriMesh out;
  std::vector<Index> tri;
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const Index* t = m.tri + 3 * f;
    if (removed[t[0]] || removed[t[1]] || removed[t[2]])
      continue;
    tri.insert(tri.end(), t, t + 3);
  }
  for (Index v : tri)
    newIndex[v] = 0;
  for (std::size_t v = 0; v < m.num_vertices; ++v)
    if (newIndex[v] == 0)
    {
      newIndex[v] = static_cast<Index>(out.num_vertices());
      out.xyz.insert(out.xyz.end(), m.xyz + 3 * v, m.xyz + 3 * v + 3);
    }
  out.tri.reserve(tri.size());
  for (Index v : tri)
    out.tri.push_back(newIndex[v]);
  return out;
}
} // namespace meshmark
