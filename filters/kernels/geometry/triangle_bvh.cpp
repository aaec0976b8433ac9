// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/triangle_bvh.h"

#include "mesh/vec3.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace meshmark
{
namespace
{
// Squared distance from p to an axis-aligned box (0 inside).
inline double BoxDist2(const double* p, const double* lo, const double* hi)
{
  double s = 0;
  for (int k = 0; k < 3; ++k)
  {
    const double d = p[k] < lo[k] ? lo[k] - p[k] : (p[k] > hi[k] ? p[k] - hi[k] : 0.0);
    s += d * d;
  }
  return s;
}
// The part [t0, t1] of [-max_t, max_t] where origin + t dir lies in the
// box (slabs); false when none.
inline bool LineInBox(const double* o,
  const double* d,
  double max_t,
  const double* lo,
  const double* hi,
  double& t0,
  double& t1)
{
  t0 = -max_t;
  t1 = max_t;
  for (int k = 0; k < 3; ++k)
  {
    if (d[k] == 0)
    {
      if (o[k] < lo[k] || o[k] > hi[k])
        return false;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b)
      std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1)
      return false;
  }
  return true;
}

// Smallest |t| over [t0, t1].
inline double NearestAbs(double t0, double t1)
{
  return t0 <= 0 && t1 >= 0 ? 0.0 : std::min(std::fabs(t0), std::fabs(t1));
}

constexpr Index kLeafSize = 8;

// Nodes of the tree over n faces (median splits down to kLeafSize): the
// exact count, so that the node array is allocated once.
std::size_t NodeCount(Index n)
{
  if (n <= kLeafSize)
    return 1;
  return 1 + NodeCount(n / 2) + NodeCount(n - n / 2);
}
} // namespace

bool LineCrossesTriangle(const double* o,
  const double* w,
  const double* a,
  const double* b,
  const double* c,
  double& t,
  double margin)
{
  const double e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double p[3] = {
    w[1] * e2[2] - w[2] * e2[1], w[2] * e2[0] - w[0] * e2[2], w[0] * e2[1] - w[1] * e2[0]
  };
  const double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
  if (det == 0)
    return false;
  const double inv = 1.0 / det;
  const double s[3] = { o[0] - a[0], o[1] - a[1], o[2] - a[2] };
  const double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) * inv;
  if (u < -margin || u > 1 + margin)
    return false;
  const double q[3] = {
    s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]
  };
  const double v = (w[0] * q[0] + w[1] * q[1] + w[2] * q[2]) * inv;
  if (v < -margin || u + v > 1 + margin)
    return false;
  t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) * inv;
  return true;
}

void ClosestPointOnTriangle(const double* p,
  const double* a,
  const double* b,
  const double* c,
  double* closest,
  double* weights)
{
  // Voronoi regions of the triangle's corners, edges and interior, decided
  // by the signs of dot products with the edge vectors.
  const double ab[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double ac[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double ap[3] = { p[0] - a[0], p[1] - a[1], p[2] - a[2] };
  auto set = [&](double wa, double wb, double wc)
  {
    weights[0] = wa;
    weights[1] = wb;
    weights[2] = wc;
    for (int k = 0; k < 3; ++k)
      closest[k] = wa * a[k] + wb * b[k] + wc * c[k];
  };
  const double d1 = Dot(ab, ap), d2 = Dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return set(1, 0, 0);
  const double bp[3] = { p[0] - b[0], p[1] - b[1], p[2] - b[2] };
  const double d3 = Dot(ab, bp), d4 = Dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return set(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
  {
    const double den = d1 - d3;
    const double v = den > 0 ? d1 / den : 0.0;
    return set(1 - v, v, 0);
  }
  const double cp[3] = { p[0] - c[0], p[1] - c[1], p[2] - c[2] };
  const double d5 = Dot(ab, cp), d6 = Dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return set(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
  {
    const double den = d2 - d6;
    const double w = den > 0 ? d2 / den : 0.0;
    return set(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
  {
    const double den = (d4 - d3) + (d5 - d6);
    const double w = den > 0 ? (d4 - d3) / den : 0.0;
    return set(0, 1 - w, w);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0))
  {
    // Degenerate (zero-area) triangle: the nearest corner.
    const double da = Dist2(p, a), db = Dist2(p, b), dc = Dist2(p, c);
    if (da <= db && da <= dc)
      return set(1, 0, 0);
    return db <= dc ? set(0, 1, 0) : set(0, 0, 1);
  }
  const double v = vb / sum, w = vc / sum;
  set(1 - v - w, v, w);
}

TriangleBvh::TriangleBvh(const TriMeshView& mesh)
  : mesh_(mesh)
{
  const Index n = static_cast<Index>(mesh.num_faces);
  order_.resize(static_cast<std::size_t>(n));
  std::vector<std::array<double, 3>> centroid(static_cast<std::size_t>(n));
  for (Index f = 0; f < n; ++f)
  {
    order_[static_cast<std::size_t>(f)] = f;
    for (int k = 0; k < 3; ++k)
      centroid[static_cast<std::size_t>(f)][k] =
        (mesh.xyz[3 * mesh.tri[3 * f] + k] + mesh.xyz[3 * mesh.tri[3 * f + 1] + k] +
          mesh.xyz[3 * mesh.tri[3 * f + 2] + k]) /
        3.0;
  }
  nodes_.reserve(NodeCount(n));
  if (n > 0)
    Build(0, n, centroid);
}

Index TriangleBvh::Build(Index begin, Index end, std::vector<std::array<double, 3>>& centroid)
{
  const Index id = static_cast<Index>(nodes_.size());
  nodes_.push_back({});
  Node node;
  for (int k = 0; k < 3; ++k)
  {
    node.lo[k] = std::numeric_limits<double>::infinity();
    node.hi[k] = -std::numeric_limits<double>::infinity();
  }
  double clo[3] = { node.lo[0], node.lo[1], node.lo[2] };
  double chi[3] = { node.hi[0], node.hi[1], node.hi[2] };
  for (Index i = begin; i < end; ++i)
  {
    const Index f = order_[static_cast<std::size_t>(i)];
    for (int c = 0; c < 3; ++c)
    {
      const double* x = mesh_.xyz + 3 * mesh_.tri[3 * f + c];
      for (int k = 0; k < 3; ++k)
      {
        node.lo[k] = std::min(node.lo[k], x[k]);
        node.hi[k] = std::max(node.hi[k], x[k]);
      }
    }
    for (int k = 0; k < 3; ++k)
    {
      clo[k] = std::min(clo[k], centroid[static_cast<std::size_t>(f)][k]);
      chi[k] = std::max(chi[k], centroid[static_cast<std::size_t>(f)][k]);
    }
  }
  if (end - begin <= kLeafSize)
  {
    node.first = begin;
    node.count = end - begin;
    nodes_[static_cast<std::size_t>(id)] = node;
    return id;
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (chi[k] - clo[k] > chi[axis] - clo[axis])
      axis = k;
  const Index mid = begin + (end - begin) / 2;
  // Median split; ties between equal centroids broken by face index, so the
  // tree is the same on every run.
  std::nth_element(order_.begin() + begin,
    order_.begin() + mid,
    order_.begin() + end,
    [&](Index x, Index y)
    {
      const double cx = centroid[static_cast<std::size_t>(x)][axis];
      const double cy = centroid[static_cast<std::size_t>(y)][axis];
      return cx < cy || (cx == cy && x < y);
    });
  Build(begin, mid, centroid);
  node.first = Build(mid, end, centroid);
  node.count = 0;
  nodes_[static_cast<std::size_t>(id)] = node;
  return id;
}

ClosestHit TriangleBvh::Closest(const double* p,
  const Index* hints,
  std::size_t num_hints,
  std::size_t* faces_tried) const
{
  std::size_t tried = 0;
  ClosestHit best;
  double best2 = std::numeric_limits<double>::infinity();
  if (nodes_.empty())
  {
    best.distance = best2;
    return best;
  }
  double q[3], w[3];
  // The smallest (squared distance, face index) wins, whatever the order in
  // which faces are tried: a box farther than the best so far holds no
  // face that could still win.
  auto tryFace = [&](Index f)
  {
    ++tried;
    const Index* t = mesh_.tri + 3 * f;
    ClosestPointOnTriangle(
      p, mesh_.xyz + 3 * t[0], mesh_.xyz + 3 * t[1], mesh_.xyz + 3 * t[2], q, w);
    const double d2 = Dist2(p, q);
    if (d2 < best2 || (d2 == best2 && f < best.face))
    {
      best2 = d2;
      best.face = f;
      std::copy(q, q + 3, best.point.begin());
      std::copy(w, w + 3, best.weights.begin());
    }
  };
  for (std::size_t h = 0; h < num_hints; ++h)
    if (hints[h] >= 0 && static_cast<std::size_t>(hints[h]) < mesh_.num_faces)
      tryFace(hints[h]);
  auto isHint = [&](Index f)
  {
    for (std::size_t h = 0; h < num_hints; ++h)
      if (hints[h] == f)
        return true;
    return false;
  };
  // Each entry keeps its box's distance, computed once when its parent was
  // opened; a box is skipped when farther than the best so far, at push
  // and again at pop (the best may have improved in between).
  struct Entry
  {
    Index id;
    double dist2;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = { 0, BoxDist2(p, nodes_[0].lo, nodes_[0].hi) };
  while (top > 0)
  {
    const Entry e = stack[--top];
    if (e.dist2 > best2)
      continue;
    const Node& node = nodes_[static_cast<std::size_t>(e.id)];
    if (node.count > 0)
    {
      for (Index i = node.first; i < node.first + node.count; ++i)
      {
        const Index f = order_[static_cast<std::size_t>(i)];
        if (!isHint(f))
          tryFace(f);
      }
      continue;
    }
    // Visit the nearer child first (pushed last).
    const Index left = e.id + 1, right = node.first;
    const Node& l = nodes_[static_cast<std::size_t>(left)];
    const Node& r = nodes_[static_cast<std::size_t>(right)];
    const double dl = BoxDist2(p, l.lo, l.hi), dr = BoxDist2(p, r.lo, r.hi);
    const Entry near = dl <= dr ? Entry{ left, dl } : Entry{ right, dr };
    const Entry far = dl <= dr ? Entry{ right, dr } : Entry{ left, dl };
    if (far.dist2 <= best2)
      stack[top++] = far;
    if (near.dist2 <= best2)
      stack[top++] = near;
  }
  best.distance = std::sqrt(best2);
  if (faces_tried)
    *faces_tried += tried;
  return best;
}

LineHit TriangleBvh::NearestOnLine(const double* origin, const double* dir, double max_t) const
{
  LineHit best;
  double bestAbs = std::numeric_limits<double>::infinity();
  if (nodes_.empty() || !(max_t >= 0))
    return best;
  struct Entry
  {
    Index id;
    double near; // smallest |t| the box can hold
  };
  Entry stack[128];
  int top = 0;
  double t0, t1;
  if (!LineInBox(origin, dir, max_t, nodes_[0].lo, nodes_[0].hi, t0, t1))
    return best;
  stack[top++] = { 0, NearestAbs(t0, t1) };
  while (top > 0)
  {
    const Entry e = stack[--top];
    if (e.near > bestAbs)
      continue;
    const Node& node = nodes_[static_cast<std::size_t>(e.id)];
    if (node.count > 0)
    {
      for (Index i = node.first; i < node.first + node.count; ++i)
      {
        const Index f = order_[static_cast<std::size_t>(i)];
        const Index* c = mesh_.tri + 3 * f;
        // A margin of 1e-9 in the barycentric coordinates: a line through a
        // shared corner or edge meets at least one face around it whatever
        // the rounding.
        double t;
        if (!LineCrossesTriangle(origin,
              dir,
              mesh_.xyz + 3 * c[0],
              mesh_.xyz + 3 * c[1],
              mesh_.xyz + 3 * c[2],
              t,
              1e-9) ||
            !(std::fabs(t) <= max_t))
          continue;
        const double a = std::fabs(t);
        if (a < bestAbs || (a == bestAbs && f < best.face))
        {
          bestAbs = a;
          best.t = t;
          best.face = f;
        }
      }
      continue;
    }
    const Index kids[2] = { e.id + 1, node.first };
    Entry open[2];
    int n = 0;
    for (const Index k : kids)
    {
      const Node& b = nodes_[static_cast<std::size_t>(k)];
      if (LineInBox(origin, dir, max_t, b.lo, b.hi, t0, t1) && NearestAbs(t0, t1) <= bestAbs)
        open[n++] = { k, NearestAbs(t0, t1) };
    }
    // The nearer box is visited first (pushed last).
    if (n == 2 && open[0].near < open[1].near)
      std::swap(open[0], open[1]);
    for (int k = 0; k < n; ++k)
      stack[top++] = open[k];
  }
  return best;
}

} // namespace meshmark
