// SPDX-License-Identifier: GPL-3.0-or-later
#include "cho_vertex_norm.h"

#include "crypto/keyed_prf.h"
#include "geometry/histogram_mapping.h"
#include "geometry/mesh_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace meshmark
{
std::vector<std::size_t> ChoBinAssignment(const std::string& key, std::size_t num_bits)
{
  return KeyedStream(key, "cho-bin-assignment").Permutation(num_bits);
}

namespace
{
// Norm histogram of the current coordinates: bins of equal width between the
// smallest and largest norm, vertices grouped by bin (counting sort, stable).
struct NormBins
{
  std::vector<double> rho;
  std::vector<double> weight; // empty = equal weights
  Vec3 centre{ 0, 0, 0 };
  double rho_min = 0, rho_max = 0;
  std::size_t num_bins = 0;
  std::vector<int> bin_of;
  std::vector<std::size_t> start; // num_bins + 1
  std::vector<std::size_t> members;

  double Lower(std::size_t b) const
  {
    return rho_min + (rho_max - rho_min) * static_cast<double>(b) / static_cast<double>(num_bins);
  }
  double Upper(std::size_t b) const { return Lower(b + 1); }
};

NormBins BuildBins(const TriMeshView& m, const double* xyz, std::size_t nbins, bool area_weighted)
{
  const TriMeshView cur{ xyz, m.num_vertices, m.tri, m.num_faces };
  const Vec3 c = area_weighted ? SurfaceCentroid(cur) : VertexCentroid(xyz, m.num_vertices);
  NormBins h;
  h.centre = c;
  h.num_bins = nbins;
  h.rho.resize(m.num_vertices);
  for (std::size_t i = 0; i < m.num_vertices; ++i)
  {
    const double dx = xyz[3 * i] - c[0], dy = xyz[3 * i + 1] - c[1], dz = xyz[3 * i + 2] - c[2];
    h.rho[i] = std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  if (area_weighted)
    h.weight = VertexAreas(cur);
  const auto mm = std::minmax_element(h.rho.begin(), h.rho.end());
  h.rho_min = *mm.first;
  h.rho_max = *mm.second;
  const double width = (h.rho_max - h.rho_min) / static_cast<double>(nbins);
  h.bin_of.resize(m.num_vertices);
  h.start.assign(nbins + 1, 0);
  for (std::size_t i = 0; i < m.num_vertices; ++i)
  {
    long b = width > 0 ? static_cast<long>((h.rho[i] - h.rho_min) / width) : 0;
    b = std::clamp(b, 0L, static_cast<long>(nbins) - 1);
    h.bin_of[i] = static_cast<int>(b);
    ++h.start[b + 1];
  }
  for (std::size_t b = 0; b < nbins; ++b)
    h.start[b + 1] += h.start[b];
  h.members.resize(m.num_vertices);
  std::vector<std::size_t> fill(h.start.begin(), h.start.end() - 1);
  for (std::size_t i = 0; i < m.num_vertices; ++i)
    h.members[fill[h.bin_of[i]]++] = i;
  return h;
}

// Statistic of bin b in soft units, and its mapping values y.
double BinSoft(const NormBins& h,
  std::size_t b,
  const ChoOptions& o,
  std::vector<double>& y,
  std::vector<double>& w)
{
  const double lo = h.Lower(b), hi = h.Upper(b);
  const std::size_t n = h.start[b + 1] - h.start[b];
  y.resize(n);
  w.resize(n);
  for (std::size_t j = 0; j < n; ++j)
  {
    const std::size_t i = h.members[h.start[b] + j];
    const double x = NormaliseInBin(o.variant, h.rho[i], lo, hi);
    y[j] = MappingValue(o.variant, x);
    w[j] = h.weight.empty() ? 1.0 : h.weight[i];
  }
  return SoftStatistic(o.variant, y.data(), w.data(), n, o.strength);
}
} // namespace

ChoEmbedResult ChoEmbed(const TriMeshView& m,
  const std::vector<std::uint8_t>& bits,
  const std::vector<std::size_t>& assignment,
  const ChoOptions& o,
  const ParallelFor& parallel)
{
  const std::size_t nbins = bits.size();
  if (nbins == 0 || assignment.size() != nbins)
    throw std::invalid_argument("Cho embedding: bits and bin assignment differ in size");
  if (m.num_vertices < 2 * nbins)
    throw InputError("mesh has " + std::to_string(m.num_vertices) + " vertices: too few for " +
                     std::to_string(nbins) + " bins");
  if (!(o.strength > 0 && o.strength < 0.5))
    throw std::invalid_argument("Cho strength must lie in (0, 0.5)");

  ChoEmbedResult res;
  res.xyz.assign(m.xyz, m.xyz + 3 * m.num_vertices);
  std::vector<int> wanted(nbins);
  for (std::size_t i = 0; i < nbins; ++i)
    wanted[assignment[i]] = bits[i] ? 1 : -1;

  // A pass fixes the centre and bins from the current coordinates and maps
  // each bin that misses its target. Moving vertices shifts the centre a
  // little, so passes repeat until every bin holds (usually after 2).
  const double neutral = NeutralStatistic(o.variant), scale = StatisticScale(o.variant, o.strength);
  for (int pass = 0; pass < o.max_passes; ++pass)
  {
    const NormBins h = BuildBins(m, res.xyz.data(), nbins, o.area_weighted);
    std::vector<double> soft(nbins);
    std::vector<char> unreached(nbins, 0);
    bool changed = false;
    std::vector<char> binChanged(nbins, 0);
    parallel(0,
      nbins,
      [&](std::size_t b0, std::size_t b1)
      {
        std::vector<double> y, w;
        for (std::size_t b = b0; b < b1; ++b)
        {
          soft[b] = BinSoft(h, b, o, y, w);
          // 0.999: the centre drift of a previous pass may leave a bin a hair
          // short of its target; that costs no robustness worth another pass.
          if (wanted[b] * soft[b] >= 0.999 || y.empty())
          {
            unreached[b] = y.empty();
            continue;
          }
          const double target = neutral + wanted[b] * scale;
          const MappingSolution sol = SolveMappingExponent(y.data(), w.data(), y.size(), target);
          unreached[b] = !sol.reached;
          // A target out of reach (a bin pinned by the extreme vertices or
          // nearly empty) is left alone: the extreme exponent would move its
          // vertices far and still not carry the bit.
          if (!sol.reached)
            continue;
          binChanged[b] = 1;
          const double lo = h.Lower(b), hi = h.Upper(b);
          for (std::size_t j = 0; j < y.size(); ++j)
          {
            const std::size_t i = h.members[h.start[b] + j];
            const double x = NormaliseInBin(o.variant, h.rho[i], lo, hi);
            const double xm = MapNormalised(x, sol.k);
            const double rho2 = DenormaliseInBin(o.variant, xm, lo, hi);
            if (h.rho[i] > 0)
            {
              // Radial move about the centre; each vertex is in one bin only,
              // so bins can be processed concurrently.
              const double f = rho2 / h.rho[i];
              for (int k = 0; k < 3; ++k)
                res.xyz[3 * i + k] = h.centre[k] + f * (res.xyz[3 * i + k] - h.centre[k]);
            }
          }
        }
      });
    for (std::size_t b = 0; b < nbins; ++b)
      changed = changed || binChanged[b];
    res.vertex_bin = h.bin_of;
    res.bin_soft = soft;
    res.passes = pass + 1;
    res.bins_unreached =
      static_cast<std::size_t>(std::count(unreached.begin(), unreached.end(), 1));
    if (!changed)
      break;
  }
  return res;
}

ChoExtractResult ChoExtract(const TriMeshView& m,
  const std::vector<std::size_t>& assignment,
  const ChoOptions& o)
{
  const std::size_t nbins = assignment.size();
  if (nbins == 0)
    throw std::invalid_argument("Cho extraction: zero bits");
  if (m.num_vertices < nbins)
    throw InputError("mesh has too few vertices for " + std::to_string(nbins) + " bins");
  const NormBins h = BuildBins(m, m.xyz, nbins, o.area_weighted);
  ChoExtractResult r;
  r.soft.resize(nbins);
  std::vector<double> y, w;
  for (std::size_t i = 0; i < nbins; ++i)
    r.soft[i] = BinSoft(h, assignment[i], o, y, w);
  r.vertex_bin = h.bin_of;
  return r;
}
} // namespace meshmark
