// SPDX-License-Identifier: GPL-3.0-or-later
#include "fast_marching.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <stdexcept>
#include <utility>

namespace meshmark
{
namespace
{
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxUnfold = 16;

struct V3
{
  double x, y, z;
};
inline V3 At(const double* xyz, Index i)
{
  return { xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2] };
}
inline V3 Sub(V3 a, V3 b)
{
  return { a.x - b.x, a.y - b.y, a.z - b.z };
}
inline V3 Add(V3 a, V3 b)
{
  return { a.x + b.x, a.y + b.y, a.z + b.z };
}
inline V3 Mul(V3 a, double s)
{
  return { a.x * s, a.y * s, a.z * s };
}
inline double Dot(V3 a, V3 b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline double Norm(V3 a)
{
  return std::sqrt(Dot(a, a));
}

// Planar wavefront update of C from P (dP) and Q (dQ), all in one plane.
// Returns inf when the virtual source's ray to C does not cross PQ.
double SolveTriangle(V3 c, V3 p, double dP, V3 q, double dQ, V3* direction)
{
  const V3 e = Sub(q, p);
  const double L = Norm(e);
  if (!(L > 0))
    return kInf;
  const V3 ex = Mul(e, 1.0 / L);
  const V3 cp = Sub(c, p);
  const double cx = Dot(cp, ex);
  const V3 perp = Sub(cp, Mul(ex, cx));
  const double cy = Norm(perp);
  if (!(cy > 0))
    return kInf;
  const V3 ey = Mul(perp, 1.0 / cy);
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
    *direction = Add(Mul(ex, dx / d), Mul(ey, dy / d));
  return d;
}

inline std::uint64_t EdgeKey(Index a, Index b)
{
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (hi << 32) | lo;
}
} // namespace

FastMarching::FastMarching(const TriMeshView& mesh)
  : mesh_(mesh)
{
  const std::size_t n = mesh.num_vertices, nf = mesh.num_faces;
  if (n >= (std::size_t(1) << 32))
    throw InputError("fast marching: too many vertices");
  vf_start_.assign(n + 1, 0);
  for (std::size_t i = 0; i < 3 * nf; ++i)
    ++vf_start_[static_cast<std::size_t>(mesh.tri[i]) + 1];
  for (std::size_t i = 0; i < n; ++i)
    vf_start_[i + 1] += vf_start_[i];
  vf_.resize(3 * nf);
  std::vector<Index> fill(vf_start_.begin(), vf_start_.end() - 1);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      vf_[static_cast<std::size_t>(fill[static_cast<std::size_t>(mesh.tri[3 * f + k])]++)] =
        static_cast<Index>(f);
  // Face across each face edge (e: corners e, e+1); -1 on a boundary or
  // a non-manifold edge.
  std::vector<std::pair<std::uint64_t, Index>> edges;
  edges.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      edges.push_back({ EdgeKey(mesh.tri[3 * f + k], mesh.tri[3 * f + (k + 1) % 3]),
        static_cast<Index>(3 * f + k) });
  std::sort(edges.begin(), edges.end());
  face_adj_.assign(3 * nf, -1);
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first)
      ++j;
    if (j - i == 2)
    {
      face_adj_[static_cast<std::size_t>(edges[i].second)] = edges[i + 1].second / 3;
      face_adj_[static_cast<std::size_t>(edges[i + 1].second)] = edges[i].second / 3;
    }
    i = j;
  }
  SetGeometry(mesh.xyz);
}

void FastMarching::SetGeometry(const double* xyz)
{
  const std::size_t nf = mesh_.num_faces;
  const double* X = xyz;
  xyz_ = xyz;
  xyz_geometry_ = xyz;
  split_vertex_.clear();
  split_s_.clear();
  split_t_.clear();
  unsplit_ = 0;
  split_of_corner_.assign(3 * nf, -1);
  auto across = [&](Index a, Index b, Index face) -> Index
  {
    for (int e = 0; e < 3; ++e)
    {
      const Index u = mesh_.tri[3 * face + e], v = mesh_.tri[3 * face + (e + 1) % 3];
      if ((u == a && v == b) || (u == b && v == a))
        return face_adj_[static_cast<std::size_t>(3 * face + e)];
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
  struct P2
  {
    double x, y;
  };
  auto len = [&](Index a, Index b) { return Norm(Sub(At(X, a), At(X, b))); };

  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
    {
      const Index C = mesh_.tri[3 * f + k], A = mesh_.tri[3 * f + (k + 1) % 3],
                  B = mesh_.tri[3 * f + (k + 2) % 3];
      const V3 ca = Sub(At(X, A), At(X, C)), cb = Sub(At(X, B), At(X, C));
      if (Dot(ca, cb) >= 0)
        continue; // acute or right: no split needed
      // 2D frame: C at the origin, A on the x axis, B above.
      const double la = Norm(ca), lb = Norm(cb);
      if (!(la > 0 && lb > 0))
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
        const double ex = q2.x - p2.x, ey = q2.y - p2.y, L = std::hypot(ex, ey);
        if (!(L > 0))
          break;
        const double lpx = len(p, x), lqx = len(q, x);
        const double xs = (lpx * lpx - lqx * lqx + L * L) / (2 * L);
        const double h = std::sqrt(std::max(0.0, lpx * lpx - xs * xs));
        double nx = -ey / L, ny = ex / L;
        if ((r2.x - p2.x) * nx + (r2.y - p2.y) * ny > 0)
        {
          nx = -nx;
          ny = -ny;
        }
        const P2 x2{ p2.x + xs * ex / L + h * nx, p2.y + xs * ey / L + h * ny };
        const double onA = x2.x * a2.x + x2.y * a2.y, onB = x2.x * b2.x + x2.y * b2.y;
        if (onA > 0 && onB > 0)
        {
          // D = A + s (B - A) + t |AB| n, n the unit normal of AB away from C.
          const double abx = b2.x - a2.x, aby = b2.y - a2.y, lab2 = abx * abx + aby * aby;
          const double s = ((x2.x - a2.x) * abx + (x2.y - a2.y) * aby) / lab2;
          const double px = x2.x - a2.x - s * abx, py = x2.y - a2.y - s * aby;
          const double t = std::sqrt(px * px + py * py) / std::sqrt(lab2);
          split_of_corner_[3 * f + static_cast<std::size_t>(k)] =
            static_cast<int>(split_vertex_.size());
          split_vertex_.push_back(x);
          split_s_.push_back(s);
          split_t_.push_back(t);
          found = true;
        }
        else if (onB <= 0)
        {
          r2 = p2; // x lies towards A: the section crosses edge (x, q)
          p = x;
          p2 = x2;
          face = g;
        }
        else
        {
          r2 = q2; // towards B: the section crosses edge (p, x)
          q = x;
          q2 = x2;
          face = g;
        }
      }
      unsplit_ += !found;
    }
  // Dependents: when D is accepted, the split corners it supports update.
  const std::size_t n = mesh_.num_vertices;
  dep_start_.assign(n + 1, 0);
  for (std::size_t c = 0; c < split_of_corner_.size(); ++c)
    if (split_of_corner_[c] >= 0)
      ++dep_start_[static_cast<std::size_t>(
                     split_vertex_[static_cast<std::size_t>(split_of_corner_[c])]) +
                   1];
  for (std::size_t i = 0; i < n; ++i)
    dep_start_[i + 1] += dep_start_[i];
  dep_corner_.resize(static_cast<std::size_t>(dep_start_[n]));
  std::vector<Index> fill(dep_start_.begin(), dep_start_.end() - 1);
  for (std::size_t c = 0; c < split_of_corner_.size(); ++c)
    if (split_of_corner_[c] >= 0)
    {
      const auto d =
        static_cast<std::size_t>(split_vertex_[static_cast<std::size_t>(split_of_corner_[c])]);
      dep_corner_[static_cast<std::size_t>(fill[d]++)] = static_cast<Index>(c);
    }
}

double FastMarching::Evaluate(Index v, const double* pos, double* direction) const
{
  const V3 p{ pos[0], pos[1], pos[2] };
  double best = kInf;
  V3 bestDir{ 0, 0, 0 };
  auto offer = [&](double d, V3 dir)
  {
    if (d < best)
    {
      best = d;
      bestDir = dir;
    }
  };
  auto edge = [&](Index a)
  {
    const V3 e = Sub(p, At(xyz_, a));
    const double l = Norm(e);
    offer(dist_[static_cast<std::size_t>(a)] + l, l > 0 ? Mul(e, 1.0 / l) : V3{ 0, 0, 0 });
  };
  for (Index j = vf_start_[static_cast<std::size_t>(v)];
       j < vf_start_[static_cast<std::size_t>(v) + 1];
       ++j)
  {
    const Index f = vf_[static_cast<std::size_t>(j)];
    int k = 0;
    while (mesh_.tri[3 * f + k] != v)
      ++k;
    const Index A = mesh_.tri[3 * f + (k + 1) % 3], B = mesh_.tri[3 * f + (k + 2) % 3];
    const bool okA = accepted_[static_cast<std::size_t>(A)] != 0;
    const bool okB = accepted_[static_cast<std::size_t>(B)] != 0;
    if (okA)
      edge(A);
    if (okB)
      edge(B);
    const V3 a = At(xyz_, A), b = At(xyz_, B);
    const int sp = split_of_corner_[static_cast<std::size_t>(3 * f + k)];
    V3 dir{ 0, 0, 0 };
    if (sp < 0)
    {
      if (okA && okB)
      {
        const double d = SolveTriangle(
          p, a, dist_[static_cast<std::size_t>(A)], b, dist_[static_cast<std::size_t>(B)], &dir);
        offer(d, dir);
      }
      continue;
    }
    const Index D = split_vertex_[static_cast<std::size_t>(sp)];
    if (!accepted_[static_cast<std::size_t>(D)] || !(okA || okB))
      continue;
    // D at its unfolded place in the plane of (A, B, v).
    const V3 e = Sub(b, a);
    const double L = Norm(e);
    const V3 ca = Sub(p, a);
    const V3 perp = Sub(ca, Mul(e, Dot(ca, e) / (L * L)));
    const double pl = Norm(perp);
    if (!(L > 0 && pl > 0))
      continue;
    const V3 d3 = Sub(Add(a, Mul(e, split_s_[static_cast<std::size_t>(sp)])),
      Mul(perp, split_t_[static_cast<std::size_t>(sp)] * L / pl));
    const double dD = dist_[static_cast<std::size_t>(D)];
    if (okA)
      offer(SolveTriangle(p, a, dist_[static_cast<std::size_t>(A)], d3, dD, &dir), dir);
    if (okB)
      offer(SolveTriangle(p, d3, dD, b, dist_[static_cast<std::size_t>(B)], &dir), dir);
  }
  if (direction)
  {
    direction[0] = bestDir.x;
    direction[1] = bestDir.y;
    direction[2] = bestDir.z;
  }
  return best;
}

std::vector<double> FastMarching::Distances(const SurfacePoint& source)
{
  return March(source, xyz_geometry_, Visitor());
}

std::vector<double> FastMarching::March(const SurfacePoint& source,
  const double* xyz,
  const Visitor& visit,
  std::vector<Index>* order)
{
  const std::size_t n = mesh_.num_vertices;
  if (source.face < 0 || static_cast<std::size_t>(source.face) >= mesh_.num_faces)
    throw std::invalid_argument("fast marching: the source triangle is not in the mesh");
  xyz_ = xyz;
  dist_.assign(n, kInf);
  accepted_.assign(n, 0);
  std::vector<std::array<double, 3>>& dir = dir_;
  dir.assign(n, { 0, 0, 0 });
  using Item = std::pair<double, Index>;
  heap_storage_.clear();
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap(
    std::greater<Item>(), std::move(heap_storage_));
  const V3 s{ source.point[0], source.point[1], source.point[2] };
  for (int k = 0; k < 3; ++k)
  {
    const Index v = mesh_.tri[3 * source.face + k];
    const V3 e = Sub(At(xyz, v), s);
    const double d = Norm(e);
    if (d < dist_[static_cast<std::size_t>(v)])
    {
      dist_[static_cast<std::size_t>(v)] = d;
      if (d > 0)
        dir[static_cast<std::size_t>(v)] = { e.x / d, e.y / d, e.z / d };
      heap.push({ d, v });
    }
  }
  if (order)
  {
    order->clear();
    order->reserve(n);
  }
  std::vector<Index>& stamp = stamp_;
  stamp.assign(n, -1);
  auto relax = [&](Index w, Index by)
  {
    const auto wi = static_cast<std::size_t>(w);
    if (accepted_[wi] || stamp[wi] == by)
      return;
    stamp[wi] = by;
    double d3[3];
    const double d = Evaluate(w, xyz + 3 * w, d3);
    if (d < dist_[wi])
    {
      dist_[wi] = d;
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
    if (visit)
      dist_[vi] = visit(Front{ v, d, dir[vi] });
    if (order)
      order->push_back(v);
    for (Index j = vf_start_[vi]; j < vf_start_[vi + 1]; ++j)
    {
      const Index f = vf_[static_cast<std::size_t>(j)];
      for (int k = 0; k < 3; ++k)
        relax(mesh_.tri[3 * f + k], v);
    }
    for (Index j = dep_start_[vi]; j < dep_start_[vi + 1]; ++j)
      relax(mesh_.tri[dep_corner_[static_cast<std::size_t>(j)]], v);
  }
  return dist_;
}
} // namespace meshmark
