// SPDX-License-Identifier: GPL-3.0-or-later
// The normal-bins embedding (Benedens): the faces classified, the vertices
// moved one colour group at a time by a simplex search, the shifts measured.
#include "normal_bins_detail.h"

#include "geometry/mesh_geometry.h"
#include "mesh/mesh_topology.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace meshmark
{
using namespace normal_bins_detail;
namespace
{
// Step 1 of NormalBinEmbed: per face, its bit and original 2D point when
// it lies in a marked bin, else the marked bins it could enter (a CSR list
// per face, empty when none).
struct FaceClasses
{
  std::vector<int> bit;                  // per face: its bit, -1 unmarked
  std::vector<std::array<double, 2>> p0; // per marked face: its original 2D point
  std::vector<double> r0;                // and that point's radius
  std::vector<std::uint32_t> near_start; // per face (nf + 1)
  std::vector<std::uint16_t> near_bins;  // bins or the one entry kAllMarked
};

FaceClasses ClassifyFaces(const NormalBinLayout& L,
  const FaceNormals& n0,
  const std::vector<int>& bin0,
  const std::vector<int>& marked,
  const std::vector<std::uint16_t>& all_marked,
  double alpha,
  const ParallelFor& parallel)
{
  const std::size_t nb = L.centres.size(), nf = bin0.size();
  FaceClasses fc;
  fc.bit.assign(nf, -1);
  fc.p0.assign(nf, { 0.0, 0.0 });
  fc.r0.assign(nf, 0.0);
  fc.near_start.assign(nf + 1, 0);
  // The marked bins an unmarked face could enter: those within the bin's
  // radius plus alpha of its normal (a normal turned by at most alpha).
  // The face is "near" by that test in acos; its list keeps every bin
  // within a margin more, so that rounding cannot leave out a bin the
  // turned normal may reach. Dot products decide clear cases, acos the
  // rest. A list longer than kMaxList becomes the one entry kAllMarked,
  // which bounds the memory whatever alpha.
  constexpr double kMargin = 1e-6;
  constexpr std::size_t kMaxList = 8;
  std::vector<double> cosIn(nb), cosOut(nb), cosList(nb);
  for (std::size_t b = 0; b < nb; ++b)
  {
    const double R = L.radii[b] + alpha;
    cosIn[b] = R - kMargin >= M_PI ? -2.0 : std::cos(R - kMargin);  // above: surely near
    cosOut[b] = R + kMargin >= M_PI ? -2.0 : std::cos(R + kMargin); // at or below: surely not
    cosList[b] = R + 2 * kMargin >= M_PI ? -2.0 : std::cos(R + 2 * kMargin);
  }
  // Blocks of faces in parallel, each with its own lists (near_start[f + 1]
  // first holds face f's list length), then joined in face order.
  constexpr std::size_t kBlock = 1024;
  const std::size_t blocks = (nf + kBlock - 1) / kBlock;
  std::vector<std::vector<std::uint16_t>> lists(blocks);
  parallel(0,
    blocks,
    [&](std::size_t b0, std::size_t b1)
    {
      for (std::size_t k = b0; k < b1; ++k)
        for (std::size_t f = k * kBlock; f < std::min(nf, (k + 1) * kBlock); ++f)
        {
          const double* nn = &n0.normal[3 * f];
          if (bin0[f] >= 0 && marked[static_cast<std::size_t>(bin0[f])] >= 0)
          {
            fc.bit[f] = marked[static_cast<std::size_t>(bin0[f])];
            fc.p0[f] = Map(nn, L, static_cast<std::size_t>(bin0[f]));
            fc.r0[f] = std::hypot(fc.p0[f][0], fc.p0[f][1]);
            continue;
          }
          std::vector<std::uint16_t>& list = lists[k];
          bool isNear = false;
          const auto first = list.size();
          for (const std::uint16_t b : all_marked)
          {
            const double d = Dot(nn, L.centres[b].data());
            if (d > cosList[b])
              list.push_back(b);
            if (!isNear && d > cosOut[b])
              isNear = d > cosIn[b] || std::acos(std::clamp(d, -1.0, 1.0)) < L.radii[b] + alpha;
          }
          if (!isNear)
            list.resize(first);
          else if (list.size() - first > kMaxList)
          {
            list.resize(first);
            list.push_back(kAllMarked);
          }
          fc.near_start[f + 1] = static_cast<std::uint32_t>(list.size() - first);
        }
    });
  std::size_t total = 0;
  for (const auto& list : lists)
    total += list.size();
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("too many faces near the marked bins");
  fc.near_bins.reserve(total);
  for (std::size_t k = 0; k < blocks; ++k)
  {
    fc.near_bins.insert(fc.near_bins.end(), lists[k].begin(), lists[k].end());
    std::vector<std::uint16_t>().swap(lists[k]);
  }
  for (std::size_t f = 0; f < nf; ++f)
    fc.near_start[f + 1] += fc.near_start[f];
  return fc;
}

// Step 2: the vertices touching a marked face, in index order; each one's
// bin (of its first marked face) into vertex_bin.
std::vector<std::size_t> WorkVertices(const VertexCorners& vc,
  const FaceClasses& fc,
  const std::vector<int>& bin0,
  std::vector<int>& vertex_bin)
{
  const std::size_t nv = vc.start.size() - 1;
  vertex_bin.assign(nv, -1);
  std::vector<std::size_t> work;
  for (std::size_t v = 0; v < nv; ++v)
    for (Index k = vc.Begin(v); k < vc.End(v); ++k)
      if (fc.bit[static_cast<std::size_t>(vc.FaceAt(k))] >= 0)
      {
        vertex_bin[v] = bin0[static_cast<std::size_t>(vc.FaceAt(k))];
        work.push_back(v);
        break;
      }
  return work;
}

// Step 3: vertices that share no face are independent: a colouring of the
// work list over the vertex adjacency (greedy, in index order) gives groups
// optimised in parallel with results that do not depend on the threads.
std::vector<std::vector<std::size_t>> ColourGroups(const TriMeshView& m,
  const VertexCorners& vc,
  const std::vector<std::size_t>& work)
{
  std::vector<int> colour(m.num_vertices, -1);
  std::vector<std::vector<std::size_t>> groups;
  std::vector<char> used;
  for (std::size_t v : work)
  {
    used.assign(groups.size() + 1, 0);
    // The neighbours: the other corners of v's faces.
    for (Index k = vc.Begin(v); k < vc.End(v); ++k)
    {
      const Index* t = m.tri + 3 * vc.FaceAt(k);
      for (int j = 0; j < 3; ++j)
      {
        const int c = colour[static_cast<std::size_t>(t[j])];
        if (c >= 0)
          used[static_cast<std::size_t>(c)] = 1;
      }
    }
    std::size_t c = 0;
    while (used[c])
      ++c;
    if (c == groups.size())
      groups.emplace_back();
    groups[c].push_back(v);
    colour[v] = static_cast<int>(c);
  }
  return groups;
}

// Step 5: the result's bins and the shift of each marked bin's centre of
// mass toward its bit (unreached where it is not positive).
void MeasureShifts(const TriMeshView& m,
  const NormalBinLayout& L,
  const std::vector<std::size_t>& selected,
  const std::vector<unsigned char>& bits,
  NormalBinEmbedResult& r,
  const ParallelFor& parallel)
{
  const TriMeshView out{ r.xyz.data(), m.num_vertices, m.tri, m.num_faces };
  const FaceNormals n1 = ComputeFaceNormals(out);
  r.face_bin = AssignToBins(n1.normal, L.centres, L.radii, parallel);
  const auto com = BinCentresOfMass(n1, r.face_bin, L);
  r.shift.resize(bits.size());
  for (std::size_t i = 0; i < bits.size(); ++i)
  {
    const std::size_t b = selected[i];
    r.shift[i] = (bits[i] ? 1.0 : -1.0) * (com[b][0] - L.com[b][0]);
    if (!(r.shift[i] > 0))
      ++r.unreached;
  }
}
} // namespace

namespace
{
// The constraints and what the cost needs of them.
SearchContext MakeSearchContext(const NormalBinLayout& L,
  const std::vector<std::uint16_t>& allMarked,
  const NormalBinOptions& o,
  double alpha,
  double beta)
{
  SearchContext s;
  s.layout = &L;
  s.all_marked = &allMarked;
  s.options = &o;
  s.cos_alpha = std::cos(alpha);
  s.cos_beta = std::cos(beta);
  s.cos_radius.resize(L.centres.size());
  for (std::size_t b = 0; b < L.centres.size(); ++b)
    s.cos_radius[b] = std::cos(L.radii[b]);
  return s;
}

// Step 4's search of one vertex: the faces around it, then `refinements`
// bounded simplex searches (nlopt) from where it is, each kept only if it
// lowers the cost. Delta: the search range of this iteration.
class VertexSearch
{
public:
  VertexSearch(const TriMeshView& m,
    const VertexCorners& vc,
    const FaceNormals& n0,
    const FaceClasses& fc,
    const std::vector<int>& bin0,
    const std::vector<unsigned char>& bits,
    const NormalBinOptions& o,
    std::vector<double>& xyz)
    : M(m)
    , Vc(vc)
    , N0(n0)
    , Fc(fc)
    , Bin0(bin0)
    , Bits(bits)
    , O(o)
    , Xyz(xyz)
  {
  }

  void Optimise(std::size_t v, SearchContext& c, nlopt_opt opt) const
  {
    double* P = &Xyz[3 * v];
    // The faces around P, with the other corners in cyclic order after P.
    c.faces.clear();
    bool selfFace = false;
    for (Index k = Vc.Begin(v); k < Vc.End(v); ++k)
    {
      const auto f = static_cast<std::size_t>(Vc.FaceAt(k));
      const auto at = static_cast<std::size_t>(Vc.corner[static_cast<std::size_t>(k)]) % 3;
      FaceTerm t;
      t.q1 = &Xyz[3 * M.tri[3 * f + (at + 1) % 3]];
      t.q2 = &Xyz[3 * M.tri[3 * f + (at + 2) % 3]];
      std::copy(&N0.normal[3 * f], &N0.normal[3 * f] + 3, t.original);
      if (Fc.bit[f] >= 0)
      {
        t.bin = Bin0[f];
        t.sign = Bits[static_cast<std::size_t>(Fc.bit[f])] ? 1.0 : -1.0;
        t.x0 = Fc.p0[f][0];
        t.r0 = Fc.r0[f];
      }
      t.near_begin = Fc.near_bins.data() + Fc.near_start[f];
      t.near_end = Fc.near_bins.data() + Fc.near_start[f + 1];
      c.faces.push_back(t);
      if (t.q1 == P || t.q2 == P)
        selfFace = true;
    }
    c.Prepare();
    // The cost depends on P only (the other corners do not move while P
    // is optimised): a refinement starts from the cost the last one
    // reached, unless a face has P twice (then its corners move with P).
    double start_cost = Cost(P, c);
    for (int ref = 0; ref < O.refinements; ++ref)
    {
      if (ref > 0 && selfFace)
      {
        c.LoadCorners();
        start_cost = Cost(P, c);
      }
      std::copy(P, P + 3, c.start);
      c.start_cost = start_cost;
      double x[3] = { P[0], P[1], P[2] };
      double lo[3], hi[3], step[3];
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = P[k] - Delta;
        hi[k] = P[k] + Delta;
        step[k] = 0.5 * Delta;
      }
      nlopt_set_lower_bounds(opt, lo);
      nlopt_set_upper_bounds(opt, hi);
      nlopt_set_initial_step(opt, step);
      nlopt_set_xtol_abs1(opt, 1e-3 * Delta);
      double best = start_cost;
      const nlopt_result res = nlopt_optimize(opt, x, &best);
      if (res < 0 || !(best < start_cost))
        break; // no improvement: keep P
      P[0] = x[0];
      P[1] = x[1];
      P[2] = x[2];
      start_cost = best;
    }
  }

  // What the next vertex's search reads of its faces, requested while the
  // current one is searched (the faces around a vertex lie anywhere in
  // memory; only the speed changes).
  void Prefetch(std::size_t v) const
  {
    for (Index k = Vc.Begin(v); k < Vc.End(v); ++k)
    {
      const auto f = static_cast<std::size_t>(Vc.FaceAt(k));
      __builtin_prefetch(&M.tri[3 * f]);
      __builtin_prefetch(&N0.normal[3 * f]);
      __builtin_prefetch(&Fc.bit[f]);
      __builtin_prefetch(&Fc.p0[f]);
      __builtin_prefetch(&Fc.near_start[f]);
    }
  }

  double Delta = 0;

private:
  const TriMeshView& M;
  const VertexCorners& Vc;
  const FaceNormals& N0;
  const FaceClasses& Fc;
  const std::vector<int>& Bin0;
  const std::vector<unsigned char>& Bits;
  const NormalBinOptions& O;
  std::vector<double>& Xyz;
};
} // namespace

NormalBinEmbedResult NormalBinEmbed(const TriMeshView& m,
  const NormalBinLayout& L,
  const std::vector<std::size_t>& selected,
  const std::vector<unsigned char>& bits,
  const NormalBinOptions& o,
  const ParallelFor& parallel)
{
  if (selected.size() != bits.size())
    throw std::invalid_argument("one selected bin per bit");
  // c2 is Delta_max at diff = 0 and 1 for a push the wrong way: past 1 the
  // cost would prefer the wrong direction.
  if (!(o.delta_max > 0 && o.delta_max <= 1))
    throw std::invalid_argument("Delta_max (the strength) must lie in (0, 1]");
  const std::size_t nb = L.centres.size(), nv = m.num_vertices;
  if (nb >= kAllMarked)
    throw std::invalid_argument("at most 65534 candidate bins");
  NormalBinEmbedResult r;
  r.xyz.assign(m.xyz, m.xyz + 3 * nv);
  std::vector<int> marked(nb, -1);
  for (std::size_t i = 0; i < selected.size(); ++i)
    marked[selected[i]] = static_cast<int>(i);
  std::vector<std::uint16_t> allMarked;
  for (std::size_t b = 0; b < nb; ++b)
    if (marked[b] >= 0)
      allMarked.push_back(static_cast<std::uint16_t>(b));

  const double scale = o.scale_constraints ? o.delta_max / 0.3 : 1.0;
  const double alpha = std::min(o.alpha_deg * scale, 89.0) * kDeg;
  const double beta = std::min(o.beta_deg * scale, 89.0) * kDeg;
  const SearchContext s = MakeSearchContext(L, allMarked, o, alpha, beta);

  // Steps 1-3: the faces, the vertices to move, their independent groups.
  const FaceNormals n0 = ComputeFaceNormals(m);
  const std::vector<int> bin0 = AssignToBins(n0.normal, L.centres, L.radii, parallel);
  const FaceClasses fc = ClassifyFaces(L, n0, bin0, marked, allMarked, alpha, parallel);
  const VertexCorners vc = BuildVertexCorners(m);
  const std::vector<std::size_t> work = WorkVertices(vc, fc, bin0, r.vertex_bin);
  r.optimised_vertices = work.size();
  const std::vector<std::vector<std::size_t>> groups = ColourGroups(m, vc, work);

  // Step 4: `iterations` passes over the groups; per vertex `refinements`
  // searches from where it is.
  VertexSearch search(m, vc, n0, fc, bin0, bits, o, r.xyz);
  search.Delta = o.search_range * scale * MeanEdgeLength(m);
  std::atomic<std::size_t> evaluations{ 0 };

  std::atomic<bool> noOptimiser{ false };
  for (int it = 0; it < o.iterations; ++it)
  {
    for (const auto& group : groups)
      parallel(0,
        group.size(),
        [&](std::size_t b, std::size_t e)
        {
          SearchContext c = s; // own face list and counter per worker
          c.evaluations = 0;
          nlopt_opt opt = nlopt_create(ToNlopt(o.algorithm), 3);
          if (!opt)
          {
            noOptimiser = true;
            return;
          }
          nlopt_set_min_objective(opt, NloptCost, &c);
          nlopt_set_maxeval(opt, o.max_evaluations);
          for (std::size_t i = b; i < e; ++i)
          {
            if (i + 1 < e)
              search.Prefetch(group[i + 1]);
            search.Optimise(group[i], c, opt);
          }
          nlopt_destroy(opt);
          evaluations += c.evaluations;
        });
    if (noOptimiser)
      throw std::runtime_error("nlopt could not create an optimiser (out of memory)");
    if (o.reduce_range)
      search.Delta *= 0.5;
  }
  r.evaluations = evaluations.load();
  r.colours = groups.size();
  MeasureShifts(m, L, selected, bits, r, parallel);
  return r;
}

} // namespace meshmark
