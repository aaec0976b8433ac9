// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/normal_orientation.h"

#include "geometry/mesh_geometry.h"
#include "mesh/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace meshmark
{
namespace
{
void Flip(Index* t)
{
  std::swap(t[1], t[2]);
}

// Whether face t traverses the edge a -> b (as opposed to b -> a).
bool Traverses(const Index* t, Index a, Index b)
{
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b)
      return true;
  return false;
}
} // namespace

bool SameOrientation(const Index* a, const Index* b)
{
  for (int s = 0; s < 3; ++s)
    if (a[0] == b[s] && a[1] == b[(s + 1) % 3] && a[2] == b[(s + 2) % 3])
      return true;
  return false;
}

OrientationResult OrientByConnectivity(const TriMeshView& m)
{
  OrientationResult r;
  r.tri.assign(m.tri, m.tri + 3 * m.num_faces);
  const std::size_t nf = m.num_faces;
  // Faces connect across edges that exactly two faces share.
  const FaceNeighbours adj = BuildFaceNeighbours(m);
  std::vector<int> piece(nf, -1);
  std::vector<char> flipped(nf, 0);
  for (std::size_t seed = 0; seed < nf; ++seed)
  {
    if (piece[seed] >= 0)
      continue;
    const int id = static_cast<int>(r.components++);
    // Breadth first: members, in the order reached, is the queue.
    std::vector<Index> members{ static_cast<Index>(seed) };
    piece[seed] = id;
    for (std::size_t next = 0; next < members.size(); ++next)
    {
      const Index f = members[next];
      const Index* tf = &r.tri[static_cast<std::size_t>(3 * f)];
      for (const Index* gp = adj.Begin(static_cast<std::size_t>(f));
           gp != adj.End(static_cast<std::size_t>(f));
           ++gp)
      {
        const Index g = *gp;
        if (piece[static_cast<std::size_t>(g)] >= 0)
          continue;
        Index* tg = &r.tri[static_cast<std::size_t>(3 * g)];
        // The shared edge must run opposite ways in f and g.
        for (int k = 0; k < 3; ++k)
        {
          const Index a = tf[k], b = tf[(k + 1) % 3];
          if (std::find(tg, tg + 3, a) != tg + 3 && std::find(tg, tg + 3, b) != tg + 3)
          {
            if (Traverses(tg, a, b))
            {
              Flip(tg);
              flipped[static_cast<std::size_t>(g)] ^= 1;
            }
            break;
          }
        }
        piece[static_cast<std::size_t>(g)] = id;
        members.push_back(g);
      }
    }
    // Outward: a positive signed volume about the piece's vertex mean.
    double c[3] = { 0, 0, 0 };
    for (const Index f : members)
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          c[d] += m.xyz[3 * r.tri[static_cast<std::size_t>(3 * f + k)] + d];
    for (double& v : c)
      v /= static_cast<double>(3 * members.size());
    double vol = 0;
    for (const Index f : members)
    {
      const Index* t = &r.tri[static_cast<std::size_t>(3 * f)];
      double p[3][3];
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d)
          p[k][d] = m.xyz[3 * t[k] + d] - c[d];
      vol += p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) -
             p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
             p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
    }
    if (vol < 0)
      for (const Index f : members)
      {
        Flip(&r.tri[static_cast<std::size_t>(3 * f)]);
        flipped[static_cast<std::size_t>(f)] ^= 1;
      }
  }
  r.flipped = static_cast<std::size_t>(std::count(flipped.begin(), flipped.end(), 1));
  return r;
}

OrientationResult OrientFromCentre(const TriMeshView& m)
{
  OrientationResult r;
  r.tri.assign(m.tri, m.tri + 3 * m.num_faces);
  r.components = 0;
  double c[3] = { 0, 0, 0 };
  for (std::size_t i = 0; i < m.num_vertices; ++i)
    for (int d = 0; d < 3; ++d)
      c[d] += m.xyz[3 * i + d];
  for (double& v : c)
    v /= static_cast<double>(std::max<std::size_t>(1, m.num_vertices));
  const double tangent = std::sin(5.0 * M_PI / 180.0);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    Index* t = &r.tri[3 * f];
    double ray[3];
    const Vec3 nrm = TriangleNormal(m.xyz + 3 * t[0], m.xyz + 3 * t[1], m.xyz + 3 * t[2]);
    for (int d = 0; d < 3; ++d)
      ray[d] = (m.xyz[3 * t[0] + d] + m.xyz[3 * t[1] + d] + m.xyz[3 * t[2] + d]) / 3 - c[d];
    const double dot = nrm[0] * ray[0] + nrm[1] * ray[1] + nrm[2] * ray[2];
    const double ln = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    const double lr = std::sqrt(ray[0] * ray[0] + ray[1] * ray[1] + ray[2] * ray[2]);
    if (ln > 0 && lr > 0 && std::fabs(dot) < tangent * ln * lr)
      ++r.near_tangent;
    if (dot < 0)
    {
      Flip(t);
      ++r.flipped;
    }
  }
  return r;
}
} // namespace meshmark
