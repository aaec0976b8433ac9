// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/fast_marching.h"

#include "mesh/vec3.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <utility>

namespace meshmark
{
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxUnfold = 16;
constexpr unsigned char kMaxReopen = 4;
constexpr double kSplitFromCos = 0.17; // about 80 degrees

// Planar wavefront update of C from P (dP) and Q (dQ), all in one plane.
// Returns inf when the virtual source's ray to C does not cross PQ.
double SolveTriangle(Vec3 c, Vec3 p, double dP, Vec3 q, double dQ, Vec3* direction)
{
  const Vec3 e = q - p;
  const double L = Norm(e);
  if (!(L > 0))
    return kInf;
  const Vec3 ex = e * (1.0 / L);
  const Vec3 cp = c - p;
  const double cx = Dot(cp, ex);
  const Vec3 perp = cp - ex * cx;
  const double cy = Norm(perp);
  if (!(cy > 0))
    return kInf;
  const Vec3 ey = perp * (1.0 / cy);
  const double sx = (dP * dP - dQ * dQ + L * L) / (2 * L);
  const double sy2 = dP * dP - sx * sx;
  if (sy2 < 0)
    return kInf;
  const double sy = -std::sqrt(sy2); // the source lies on the far side of PQ
  const double x0 = sx + (cx - sx) * (-sy) / (cy - sy);
  if (x0 < 0 || x0 > L)
    return kInf;
  const double dx = cx - sx, dy = cy - sy;
  const double d = std::sqrt(dx * dx + dy * dy);
  if (direction)
    *direction = (ex * (dx / d)) + (ey * (dy / d));
  return d;
}

struct P2
{
  double x, y;
};

// Unfolds vertex x across the edge (p, q) into the plane, on the far side
// from r: lpx and lqx are its distances to p and q.
P2 UnfoldAcross(P2 p2, P2 q2, P2 r2, double lpx, double lqx, bool& ok)
{
  const double ex = q2.x - p2.x, ey = q2.y - p2.y, L = std::hypot(ex, ey);
  ok = L > 0;
  if (!ok)
    return { 0, 0 };
  const double xs = (lpx * lpx - lqx * lqx + L * L) / (2 * L);
  const double h = std::sqrt(std::max(0.0, lpx * lpx - xs * xs));
  double nx = -ey / L, ny = ex / L;
  if ((r2.x - p2.x) * nx + (r2.y - p2.y) * ny > 0)
  {
    nx = -nx;
    ny = -ny;
  }
  return { p2.x + xs * ex / L + h * nx, p2.y + xs * ey / L + h * ny };
}

inline std::uint64_t EdgeKey(Index a, Index b)
{
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (hi << 32) | lo;
}
} // namespace

SurfacePoint FaceCentroid(const double* xyz, const Index* tri, Index face)
{
  SurfacePoint s;
  s.face = face;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c)
      s.point[static_cast<std::size_t>(c)] += xyz[3 * tri[3 * face + k] + c] / 3;
  return s;
}

FastMarching::FastMarching(const TriMeshView& mesh, bool split_obtuse)
  : mesh_(mesh)
  , split_obtuse_(split_obtuse)
{
  const std::size_t n = mesh.num_vertices, nf = mesh.num_faces;
  if (n >= (std::size_t(1) << 32))
    throw InputError("fast marching: too many vertices");
  if (nf >= (std::size_t(1) << 31) / 3)
    throw InputError("fast marching: too many triangles");
  auto shared = std::make_shared<Topology>();
  Topology& topo = *shared;
  topo.corners = BuildVertexCorners(mesh);
  topo.face_adj = BuildFaceAcross(mesh);
  topo_ = std::move(shared);
  SetGeometry(mesh.xyz);
}

void FastMarching::SetGeometry(const double* xyz)
{
  const std::size_t nf = mesh_.num_faces;
  const double* X = xyz;
  xyz_ = xyz;
  xyz_geometry_ = xyz;
  split_vertex_.clear();
  chain_start_.assign(1, 0);
  chain_vertex_.clear();
  chain_side_.clear();
  unsplit_ = 0;
  split_of_corner_.assign(3 * nf, -1);
  auto across = [&](Index a, Index b, Index face) -> Index
  {
    for (int e = 0; e < 3; ++e)
    {
      const Index u = mesh_.tri[3 * face + e], v = mesh_.tri[3 * face + (e + 1) % 3];
      if ((u == a && v == b) || (u == b && v == a))
        return topo_->face_adj[static_cast<std::size_t>(3 * face + e)];
    }
    return -1;
  };
  auto third = [&](Index f, Index a, Index b) -> Index
  {
    for (int k = 0; k < 3; ++k)
    {
      const Index v = mesh_.tri[3 * f + k];
      if (v != a && v != b)
        return v;
    }
    return -1;
  };
  auto len = [&](Index a, Index b) { return Norm(At(X, a) - At(X, b)); };

  for (std::size_t f = 0; f < (split_obtuse_ ? nf : 0); ++f)
    for (int k = 0; k < 3; ++k)
    {
      const Index C = mesh_.tri[3 * f + k], A = mesh_.tri[3 * f + (k + 1) % 3],
                  B = mesh_.tri[3 * f + (k + 2) % 3];
      const Vec3 ca = At(X, A) - At(X, C), cb = At(X, B) - At(X, C);
      // 2D frame: C at the origin, A on the x axis, B above.
      const double la = Norm(ca), lb = Norm(cb);
      if (!(la > 0 && lb > 0))
        continue;
      // Obtuse angles are split; so are angles above kSplitFrom, which a
      // visitor's moves may turn obtuse (Evaluate decides from the current
      // geometry which update applies).
      if (Dot(ca, cb) >= kSplitFromCos * la * lb)
        continue;
      const double cosC = Dot(ca, cb) / (la * lb);
      const P2 a2{ la, 0 }, b2{ lb * cosC, lb * std::sqrt(std::max(0.0, 1 - cosC * cosC)) };
      Index p = A, q = B, face = static_cast<Index>(f);
      P2 p2 = a2, q2 = b2, r2{ 0, 0 }; // r: the current face's third vertex
      bool found = false;
      for (int step = 0; step < kMaxUnfold && !found; ++step)
      {
        const Index g = across(p, q, face);
        if (g < 0)
          break;
        const Index x = third(g, p, q);
        if (x < 0 || x == C)
          break;
        // Unfold x into the plane, on the far side of pq from r.
        bool ok = false;
        const P2 x2 = UnfoldAcross(p2, q2, r2, len(p, x), len(q, x), ok);
        if (!ok)
          break;
        const double onA = x2.x * a2.x + x2.y * a2.y, onB = x2.x * b2.x + x2.y * b2.y;
        chain_vertex_.push_back(x);
        if (onA > 0 && onB > 0)
        {
          chain_side_.push_back(2); // D: the last of the chain
          split_of_corner_[3 * f + static_cast<std::size_t>(k)] =
            static_cast<int>(split_vertex_.size());
          split_vertex_.push_back(x);
          chain_start_.push_back(static_cast<Index>(chain_vertex_.size()));
          found = true;
        }
        else if (onB <= 0)
        {
          chain_side_.push_back(0);
          r2 = p2; // x lies towards A: the section crosses edge (x, q)
          p = x;
          p2 = x2;
          face = g;
        }
        else
        {
          chain_side_.push_back(1);
          r2 = q2; // towards B: the section crosses edge (p, x)
          q = x;
          q2 = x2;
          face = g;
        }
      }
      if (!found)
      {
        // Drop the partial chain.
        chain_vertex_.resize(static_cast<std::size_t>(chain_start_.back()));
        chain_side_.resize(static_cast<std::size_t>(chain_start_.back()));
      }
      unsplit_ += !found;
    }
  // Dependents: when a vertex of a split's chain is accepted, the corner
  // the split serves is updated again.
  const std::size_t n = mesh_.num_vertices;
  // Per chain vertex, the corners in increasing order (a counting sort
  // over the corners taken in order).
  dep_start_.assign(n + 1, 0);
  for (std::size_t c = 0; c < split_of_corner_.size(); ++c)
    if (split_of_corner_[c] >= 0)
    {
      const auto sp = static_cast<std::size_t>(split_of_corner_[c]);
      for (Index j = chain_start_[sp]; j < chain_start_[sp + 1]; ++j)
        ++dep_start_[static_cast<std::size_t>(chain_vertex_[static_cast<std::size_t>(j)]) + 1];
    }
  for (std::size_t i = 0; i < n; ++i)
    dep_start_[i + 1] += dep_start_[i];
  dep_corner_.resize(static_cast<std::size_t>(dep_start_[n]));
  std::vector<Index> next(dep_start_.begin(), dep_start_.end() - 1);
  for (std::size_t c = 0; c < split_of_corner_.size(); ++c)
    if (split_of_corner_[c] >= 0)
    {
      const auto sp = static_cast<std::size_t>(split_of_corner_[c]);
      for (Index j = chain_start_[sp]; j < chain_start_[sp + 1]; ++j)
      {
        const auto x = static_cast<std::size_t>(chain_vertex_[static_cast<std::size_t>(j)]);
        dep_corner_[static_cast<std::size_t>(next[x]++)] = static_cast<Index>(c);
      }
    }
}

// The candidates of vertex v at position pos, from its faces in order; the
// first smallest wins. Only the faces relevant(A, B, split) says may have
// changed are looked at (see March); without direction, no directions are
// computed (the distances are the same).
template<bool WithDirection, class Relevant, class Fresh>
double FastMarching::EvaluateFaces(Index v,
  const double* pos,
  double* direction,
  Relevant relevant,
  Fresh fresh) const
{
  const Vec3 p{ pos[0], pos[1], pos[2] };
  double best = kInf;
  Vec3 bestDir{ 0, 0, 0 };
  auto offer = [&](double d, Vec3 dir)
  {
    if (d < best)
    {
      best = d;
      bestDir = dir;
    }
  };
  auto edge = [&](Index a)
  {
    const Vec3 e = p - At(xyz_, a);
    const double l = Norm(e);
    if constexpr (WithDirection)
      offer(dist_[static_cast<std::size_t>(a)] + l, l > 0 ? e * (1.0 / l) : Vec3{ 0, 0, 0 });
    else
      offer(dist_[static_cast<std::size_t>(a)] + l, Vec3{ 0, 0, 0 });
  };
  Vec3* dirOut = nullptr;
  for (Index j = topo_->corners.start[static_cast<std::size_t>(v)];
       j < topo_->corners.start[static_cast<std::size_t>(v) + 1];
       ++j)
  {
    const Index f = topo_->corners.corner[static_cast<std::size_t>(j)] / 3;
    const int k = static_cast<int>(topo_->corners.corner[static_cast<std::size_t>(j)] % 3);
    const Index A = mesh_.tri[3 * f + (k + 1) % 3], B = mesh_.tri[3 * f + (k + 2) % 3];
    const int sp = split_of_corner_[static_cast<std::size_t>(3 * f + k)];
    if (!relevant(A, B, sp))
      continue;
    const bool okA = accepted_[static_cast<std::size_t>(A)] != 0;
    const bool okB = accepted_[static_cast<std::size_t>(B)] != 0;
    // An edge candidate of a neighbour accepted before the last
    // evaluation is no lower than then.
    if (okA && fresh(A))
      edge(A);
    if (okB && fresh(B))
      edge(B);
    const Vec3 a = At(xyz_, A), b = At(xyz_, B);
    Vec3 dir{ 0, 0, 0 };
    if constexpr (WithDirection)
      dirOut = &dir;
    // The angle at v as it is now: acute angles take the direct update.
    if (sp < 0 || Dot(a - p, b - p) >= 0)
    {
      if (okA && okB)
      {
        const double d = SolveTriangle(
          p, a, dist_[static_cast<std::size_t>(A)], b, dist_[static_cast<std::size_t>(B)], dirOut);
        offer(d, dir);
      }
      continue;
    }
    // The split: the chain of triangles across AB unfolded with the
    // current coordinates (a visitor may have moved its vertices), used
    // only when every vertex of the chain is accepted, so that marching
    // over the final mesh repeats the same computation.
    const Index D = split_vertex_[static_cast<std::size_t>(sp)];
    if (!(okA || okB))
      continue;
    const Index c0 = chain_start_[static_cast<std::size_t>(sp)];
    const Index c1 = chain_start_[static_cast<std::size_t>(sp) + 1];
    bool ready = true;
    for (Index j2 = c0; j2 < c1 && ready; ++j2)
      ready = accepted_[static_cast<std::size_t>(chain_vertex_[static_cast<std::size_t>(j2)])] != 0;
    if (!ready)
      continue;
    const Vec3 ca = a - p, cb = b - p;
    const double la = Norm(ca);
    if (!(la > 0))
      continue;
    const Vec3 ex = ca * (1.0 / la);
    const double bx = Dot(cb, ex);
    const Vec3 bperp = cb - ex * bx;
    const double by = Norm(bperp);
    if (!(by > 0))
      continue;
    const Vec3 ey = bperp * (1.0 / by);
    const P2 a2{ la, 0 }, b2{ bx, by };
    Index P = A, Q = B;
    P2 p2 = a2, q2 = b2, r2{ 0, 0 }, d2{ 0, 0 };
    bool ok = true;
    for (Index j2 = c0; j2 < c1 && ok; ++j2)
    {
      const Index x = chain_vertex_[static_cast<std::size_t>(j2)];
      const Vec3 X3 = At(xyz_, x);
      const P2 x2 = UnfoldAcross(p2, q2, r2, Norm(X3 - At(xyz_, P)), Norm(X3 - At(xyz_, Q)), ok);
      const char side = chain_side_[static_cast<std::size_t>(j2)];
      if (side == 0)
      {
        r2 = p2;
        P = x;
        p2 = x2;
      }
      else if (side == 1)
      {
        r2 = q2;
        Q = x;
        q2 = x2;
      }
      else
        d2 = x2;
    }
    if (!ok || !(d2.x * a2.x + d2.y * a2.y > 0 && d2.x * b2.x + d2.y * b2.y > 0))
      continue; // D left the section: the direct and edge updates remain
    const Vec3 d3 = p + (ex * d2.x + ey * d2.y);
    const double dD = dist_[static_cast<std::size_t>(D)];
    if (okA)
      offer(SolveTriangle(p, a, dist_[static_cast<std::size_t>(A)], d3, dD, dirOut), dir);
    if (okB)
      offer(SolveTriangle(p, d3, dD, b, dist_[static_cast<std::size_t>(B)], dirOut), dir);
  }
  if (WithDirection && direction)
  {
    direction[0] = bestDir[0];
    direction[1] = bestDir[1];
    direction[2] = bestDir[2];
  }
  return best;
}

double FastMarching::Evaluate(Index v, const double* pos, double* direction) const
{
  return EvaluateFaces<true>(
    v, pos, direction, [](Index, Index, int) { return true; }, [](Index) { return true; });
}

std::vector<double> FastMarching::Distances(const SurfacePoint& source)
{
  return March(source, xyz_geometry_, Visitor());
}

std::vector<double> FastMarching::March(const SurfacePoint& source,
  const double* xyz,
  const Visitor& visit)
{
  const std::size_t n = mesh_.num_vertices;
  if (source.face < 0 || static_cast<std::size_t>(source.face) >= mesh_.num_faces)
    throw std::invalid_argument("fast marching: the source triangle is not in the mesh");
  xyz_ = xyz;
  dist_.assign(n, kInf);
  accepted_.assign(n, 0);
  std::vector<std::array<double, 3>>& dir = dir_;
  // Directions only for a visitor (plain distances never read them).
  dir.assign(visit ? n : 0, { 0, 0, 0 });
  using Item = std::pair<double, Index>;
  heap_storage_.clear();
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap(
    std::greater<Item>(), std::move(heap_storage_));
  const Vec3 s{ source.point[0], source.point[1], source.point[2] };
  for (int k = 0; k < 3; ++k)
  {
    const Index v = mesh_.tri[3 * source.face + k];
    const Vec3 e = At(xyz, v) - s;
    const double d = Norm(e);
    if (d < dist_[static_cast<std::size_t>(v)])
    {
      dist_[static_cast<std::size_t>(v)] = d;
      if (visit && d > 0)
        dir[static_cast<std::size_t>(v)] = { e[0] / d, e[1] / d, e[2] / d };
      heap.push({ d, v });
    }
  }
  std::vector<Index>& stamp = stamp_;
  stamp.assign(n, -1);
  // An accepted vertex farther than the one just accepted may be offered a
  // shorter path through it (a visitor moved a vertex past its neighbours,
  // or an obtuse split's update was not causal): it is reopened, at most
  // kMaxReopen times, so that every value is the minimum over the
  // neighbours nearer than itself, as marching over the final mesh gives.
  std::vector<unsigned char>& reopened = reopened_;
  reopened.assign(n, 0);
  // Acceptance times: changed[x] is when x was last accepted (its
  // position, distance and status as a corner are those of that moment),
  // evaluated[w] when w was last evaluated. Times count acceptances.
  std::vector<Index>& changed = changed_;
  std::vector<Index>& evaluated = evaluated_;
  changed.assign(n, -2);
  evaluated.assign(n, -1);
  Index clock = 0;
  auto relax = [&](Index w, Index by)
  {
    const auto wi = static_cast<std::size_t>(w);
    if (stamp[wi] == by)
      return;
    stamp[wi] = by;
    const bool wasAccepted = accepted_[wi] != 0;
    if (wasAccepted &&
        (dist_[wi] <= dist_[static_cast<std::size_t>(by)] || reopened[wi] >= kMaxReopen))
      return;
    // Only the faces of w that changed since its last evaluation: a corner
    // (or a vertex of the split's chain) accepted since. Every other
    // candidate was offered then, with the same values, and is not below
    // dist[w] (the tentative value is the minimum of all offers made so
    // far), so the minimum, and the first face reaching it, are those of a
    // full evaluation.
    const Index since = evaluated[wi];
    const auto newer = [&](Index x) { return changed[static_cast<std::size_t>(x)] > since; };
    const auto faceChanged = [&](Index A, Index B, int sp)
    {
      if (newer(A) || newer(B))
        return true;
      if (sp < 0)
        return false;
      const auto spi = static_cast<std::size_t>(sp);
      for (Index j = chain_start_[spi]; j < chain_start_[spi + 1]; ++j)
        if (newer(chain_vertex_[static_cast<std::size_t>(j)]))
          return true;
      return false;
    };
    double d3[3] = { 0, 0, 0 };
    const double d = visit ? EvaluateFaces<true>(w, xyz + 3 * w, d3, faceChanged, newer)
                           : EvaluateFaces<false>(w, xyz + 3 * w, nullptr, faceChanged, newer);
    evaluated[wi] = clock;
    if (d < dist_[wi] - (wasAccepted ? 1e-12 * dist_[wi] : 0.0))
    {
      if (wasAccepted)
      {
        accepted_[wi] = 0;
        ++reopened[wi];
      }
      dist_[wi] = d;
      if (visit)
        dir[wi] = { d3[0], d3[1], d3[2] };
      heap.push({ d, w });
    }
  };
  while (!heap.empty())
  {
    const auto [d, v] = heap.top();
    heap.pop();
    const auto vi = static_cast<std::size_t>(v);
    if (accepted_[vi] || d != dist_[vi])
      continue;
    accepted_[vi] = 1;
    changed[vi] = ++clock;
    if (visit)
      dist_[vi] = visit(Front{ v, d, dir[vi], reopened[vi] > 0 });
    for (Index j = topo_->corners.start[vi]; j < topo_->corners.start[vi + 1]; ++j)
    {
      const Index f = topo_->corners.corner[static_cast<std::size_t>(j)] / 3;
      for (int k = 0; k < 3; ++k)
        relax(mesh_.tri[3 * f + k], v);
    }
    for (Index j = dep_start_[vi]; j < dep_start_[vi + 1]; ++j)
      relax(mesh_.tri[dep_corner_[static_cast<std::size_t>(j)]], v);
  }
  return dist_;
}
} // namespace meshmark
