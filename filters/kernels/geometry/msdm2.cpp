// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/msdm2.h"

#include "mesh/mesh_topology.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace meshmark
{
namespace
{
using V3 = Eigen::Vector3d;

V3 P(const TriMeshView& m, Index v)
{
  return V3(m.xyz[3 * v], m.xyz[3 * v + 1], m.xyz[3 * v + 2]);
}

using Adjacency = VertexAdjacency;

// Vertices reachable from `centre` through vertices within `radius` of it.
void Ball(const TriMeshView& m,
  const Adjacency& adj,
  Index centre,
  double radius,
  std::vector<Index>& out,
  std::vector<int>& mark,
  int stamp)
{
  out.clear();
  const V3 c = P(m, centre);
  out.push_back(centre);
  mark[centre] = stamp;
  for (std::size_t i = 0; i < out.size(); ++i)
  {
    const Index v = out[i];
    for (std::size_t k = adj.start[v]; k < adj.start[v + 1]; ++k)
    {
      const Index w = adj.neighbours[k];
      if (mark[w] == stamp)
        continue;
      mark[w] = stamp;
      if ((P(m, w) - c).squaredNorm() <= radius * radius)
        out.push_back(w);
    }
  }
}

// Length of the part of segment [p, q] inside the ball (c, r).
double ClippedLength(const V3& p, const V3& q, const V3& c, double r)
{
  const V3 d = q - p;
  const double a = d.squaredNorm();
  if (a == 0)
    return 0;
  const V3 f = p - c;
  const double b = 2 * f.dot(d), cc = f.squaredNorm() - r * r;
  const double disc = b * b - 4 * a * cc;
  if (disc <= 0)
    return 0;
  const double s = std::sqrt(disc);
  const double t0 = std::max(0.0, (-b - s) / (2 * a)), t1 = std::min(1.0, (-b + s) / (2 * a));
  return t1 > t0 ? (t1 - t0) * std::sqrt(a) : 0.0;
}
} // namespace

std::vector<double> CurvatureAtScale(const TriMeshView& m, double radius)
{
  // Signed dihedral angle per undirected edge, from its two faces.
  std::vector<V3> fn(m.num_faces);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const V3 n = (P(m, m.tri[3 * f + 1]) - P(m, m.tri[3 * f]))
                   .cross(P(m, m.tri[3 * f + 2]) - P(m, m.tri[3 * f]));
    fn[f] = n.norm() > 0 ? V3(n.normalized()) : V3(0, 0, 0);
  }
  struct EdgeInfo
  {
    std::size_t left = SIZE_MAX, right = SIZE_MAX; // face with a->b, face with b->a
    int count = 0;
  };
  std::map<std::pair<Index, Index>, EdgeInfo> edges;
  for (std::size_t f = 0; f < m.num_faces; ++f)
    for (int k = 0; k < 3; ++k)
    {
      const Index a = m.tri[3 * f + k], b = m.tri[3 * f + (k + 1) % 3];
      EdgeInfo& e = edges[{ std::min(a, b), std::max(a, b) }];
      (a < b ? e.left : e.right) = f;
      ++e.count;
    }
  struct Incident
  {
    Index other;
    double beta;
    std::size_t edge;
  };
  std::vector<std::vector<Incident>> incident(m.num_vertices);
  std::size_t edgeId = 0;
  for (const auto& kv : edges)
  {
    const EdgeInfo& e = kv.second;
    double beta = 0;
    if (e.count == 2 && e.left != SIZE_MAX && e.right != SIZE_MAX)
    {
      const V3& n1 = fn[e.left];
      const V3& n2 = fn[e.right];
      const V3 dir = P(m, kv.first.second) - P(m, kv.first.first);
      const double angle = std::atan2(n1.cross(n2).norm(), std::clamp(n1.dot(n2), -1.0, 1.0));
      beta = n1.cross(n2).dot(dir) >= 0 ? angle : -angle;
    }
    incident[kv.first.first].push_back({ kv.first.second, beta, edgeId });
    incident[kv.first.second].push_back({ kv.first.first, beta, edgeId });
    ++edgeId;
  }
  std::vector<int> edgeMark(edgeId, -1);

  const Adjacency adj = BuildVertexAdjacency(m);
  std::vector<double> curv(m.num_vertices, 0.0);
  std::vector<int> mark(m.num_vertices, -1);
  std::vector<Index> ball;
  const double area = M_PI * radius * radius;
  for (std::size_t v = 0; v < m.num_vertices; ++v)
  {
    Ball(m, adj, static_cast<Index>(v), radius, ball, mark, static_cast<int>(v));
    const V3 c = P(m, static_cast<Index>(v));
    Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
    for (Index a : ball)
      for (const Incident& nb : incident[a])
      {
        if (edgeMark[nb.edge] == static_cast<int>(v) || nb.beta == 0)
          continue; // each edge once; flat and border edges add nothing
        edgeMark[nb.edge] = static_cast<int>(v);
        const V3 p = P(m, a), q = P(m, nb.other);
        const double len = ClippedLength(p, q, c, radius);
        if (len <= 0)
          continue;
        const V3 e = (q - p).normalized();
        T += nb.beta * len * e * e.transpose();
      }
    T /= area;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(T, Eigen::EigenvaluesOnly);
    Eigen::Vector3d ev = es.eigenvalues().cwiseAbs();
    std::sort(ev.data(), ev.data() + 3);
    // The smallest eigenvalue belongs to the normal; the other two are the
    // principal curvatures (in absolute value).
    curv[v] = 0.5 * (ev[1] + ev[2]);
  }
  return curv;
}

std::vector<double> LocalDistortion(const TriMeshView& m,
  const std::vector<double>& c2,
  const std::vector<double>& c1,
  double h,
  double c)
{
  const Adjacency adj = BuildVertexAdjacency(m);
  std::vector<double> out(m.num_vertices, 0.0);
  std::vector<int> mark(m.num_vertices, -1);
  std::vector<Index> ball;
  const double sigma2 = (h / 2) * (h / 2);
  for (std::size_t v = 0; v < m.num_vertices; ++v)
  {
    Ball(m, adj, static_cast<Index>(v), h, ball, mark, static_cast<int>(v));
    const V3 centre = P(m, static_cast<Index>(v));
    double ws = 0, m1 = 0, m2 = 0;
    std::vector<double> w(ball.size());
    for (std::size_t i = 0; i < ball.size(); ++i)
    {
      w[i] = std::exp(-(P(m, ball[i]) - centre).squaredNorm() / (2 * sigma2));
      ws += w[i];
      m1 += w[i] * c1[ball[i]];
      m2 += w[i] * c2[ball[i]];
    }
    m1 /= ws;
    m2 /= ws;
    double v1 = 0, v2 = 0, v12 = 0;
    for (std::size_t i = 0; i < ball.size(); ++i)
    {
      const double d1 = c1[ball[i]] - m1, d2 = c2[ball[i]] - m2;
      v1 += w[i] * d1 * d1;
      v2 += w[i] * d2 * d2;
      v12 += w[i] * d1 * d2;
    }
    const double s1 = std::sqrt(v1 / ws), s2 = std::sqrt(v2 / ws), s12 = v12 / ws;
    const double L = std::fabs(m1 - m2) / (std::max(m1, m2) + c);
    const double C = std::fabs(s1 - s2) / (std::max(s1, s2) + c);
    const double S = std::fabs(s1 * s2 - s12) / (s1 * s2 + c);
    out[v] = (L + C + 0.5 * S) / 2.5;
  }
  return out;
}

double Msdm2OneWay(const TriMeshView& ref,
  const TriMeshView& dis,
  const SurfaceMatch& match,
  double dim,
  const Msdm2Options& o,
  std::vector<double>* localOut)
{
  std::vector<double> local(dis.num_vertices, 0.0);
  for (double s : o.scales)
  {
    const double r = s * dim;
    std::vector<double> cr = CurvatureAtScale(ref, r);
    std::vector<double> cd = CurvatureAtScale(dis, r);
    for (double& x : cr)
      x *= dim;
    for (double& x : cd)
      x *= dim;
    std::vector<double> matched(dis.num_vertices);
    for (std::size_t v = 0; v < dis.num_vertices; ++v)
    {
      const Index* t = ref.tri + 3 * match.face[v];
      matched[v] = match.weights[3 * v] * cr[t[0]] + match.weights[3 * v + 1] * cr[t[1]] +
                   match.weights[3 * v + 2] * cr[t[2]];
    }
    const auto l = LocalDistortion(dis, cd, matched, 5 * r, o.c);
    for (std::size_t v = 0; v < dis.num_vertices; ++v)
      local[v] += l[v] / 3.0;
  }
  double s3 = 0;
  for (double x : local)
    s3 += x * x * x;
  if (localOut)
    *localOut = local;
  return dis.num_vertices ? std::cbrt(s3 / static_cast<double>(dis.num_vertices)) : 0.0;
}
} // namespace meshmark
