// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/volume_moments.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

namespace meshmark
{
namespace
{
double H3(double a, double b, double c)
{
  return a * a * a + b * b * b + c * c * c + a * a * (b + c) + b * b * (a + c) + c * c * (a + b) +
         a * b * c;
}

// Per-element measure (signed tetra volume, or triangle area) and the
// closed-form factors for degrees 1, 2, 3.
struct Element
{
  double measure;
  double f1, f2, f3; // integral (w.x)^d = measure * f_d * h_d
  double tensor;     // integral x x^T = measure * tensor * (sum v v^T + s s^T)
};

Element MakeElement(bool surface,
  const Eigen::Vector3d& a,
  const Eigen::Vector3d& b,
  const Eigen::Vector3d& c)
{
  if (surface)
    return { 0.5 * (b - a).cross(c - a).norm(), 1.0 / 3.0, 1.0 / 6.0, 1.0 / 10.0, 1.0 / 12.0 };
  return { a.dot(b.cross(c)) / 6.0, 1.0 / 4.0, 1.0 / 10.0, 1.0 / 20.0, 1.0 / 20.0 };
}

Eigen::Vector3d Vertex(const TriMeshView& m, Index i)
{
  return Eigen::Vector3d(m.xyz[3 * i], m.xyz[3 * i + 1], m.xyz[3 * i + 2]);
}
} // namespace

std::array<double, 16> MomentFrame::Matrix() const
{
  std::array<double, 16> m{};
  for (int r = 0; r < 3; ++r)
  {
    double t = 0;
    for (int k = 0; k < 3; ++k)
    {
      m[4 * r + k] = axes[r][k];
      t -= axes[r][k] * centre[k];
    }
    m[4 * r + 3] = t;
  }
  m[15] = 1;
  return m;
}

int SymmetryAxis(const MomentFrame& f, double relative_gap)
{
  auto alike = [&](double a, double b)
  {
    const double hi = std::max(std::fabs(a), std::fabs(b));
    return !(hi > 0) || std::fabs(a - b) < relative_gap * hi;
  };
  const bool a12 = alike(f.eigenvalues[0], f.eigenvalues[1]);
  const bool a23 = alike(f.eigenvalues[1], f.eigenvalues[2]);
  if (a12 && a23)
    return 3;
  if (a12)
    return 2;
  if (a23)
    return 0;
  return -1;
}

MomentFrame MomentFrame::WithSigns(bool flip1, bool flip2) const
{
  MomentFrame f = *this;
  for (int k = 0; k < 3; ++k)
  {
    if (flip1)
      f.axes[0][k] = -f.axes[0][k];
    if (flip2)
      f.axes[1][k] = -f.axes[1][k];
  }
  if (flip1)
  {
    f.third[0] = -f.third[0];
    f.skewness[0] = -f.skewness[0];
  }
  if (flip2)
  {
    f.third[1] = -f.third[1];
    f.skewness[1] = -f.skewness[1];
  }
  if (flip1 != flip2)
  {
    for (int k = 0; k < 3; ++k)
      f.axes[2][k] = -f.axes[2][k];
    f.third[2] = -f.third[2];
    f.skewness[2] = -f.skewness[2];
  }
  return f;
}

namespace
{
// Directed edges (a, b) without their opposite (b, a); `duplicated` is set
// when a directed edge occurs twice (inconsistent orientation or a
// non-manifold edge).
std::vector<std::pair<Index, Index>> UnmatchedEdges(const TriMeshView& m, bool& duplicated)
{
  // The directed edges bucketed by their first vertex, each bucket sorted:
  // linear in the faces (the buckets hold a vertex's few edges), and the
  // edges come out in (a, b) order as a global sort would give them.
  const std::size_t n = m.num_vertices, e = 3 * m.num_faces;
  std::vector<std::size_t> start(n + 1, 0);
  for (std::size_t k = 0; k < e; ++k)
  {
    const Index a = m.tri[k];
    if (a < 0 || static_cast<std::size_t>(a) >= n)
      throw std::invalid_argument("a triangle refers to a vertex that does not exist");
    ++start[static_cast<std::size_t>(a) + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Index> to(e);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < m.num_faces; ++f)
      for (int k = 0; k < 3; ++k)
      {
        const auto a = static_cast<std::size_t>(m.tri[3 * f + k]);
        to[fill[a]++] = m.tri[3 * f + (k + 1) % 3];
      }
  }
  duplicated = false;
  for (std::size_t a = 0; a < n; ++a)
  {
    const auto b = to.begin() + static_cast<std::ptrdiff_t>(start[a]);
    const auto c = to.begin() + static_cast<std::ptrdiff_t>(start[a + 1]);
    std::sort(b, c);
    duplicated = duplicated || std::adjacent_find(b, c) != c;
  }
  std::vector<std::pair<Index, Index>> out;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t k = start[a]; k < start[a + 1]; ++k)
    {
      const auto b = static_cast<std::size_t>(to[k]);
      const auto first = to.begin() + static_cast<std::ptrdiff_t>(start[b]);
      const auto last = to.begin() + static_cast<std::ptrdiff_t>(start[b + 1]);
      if (!std::binary_search(first, last, static_cast<Index>(a)))
        out.push_back({ static_cast<Index>(a), to[k] });
    }
  return out;
}
} // namespace

MomentTopology AnalyseMomentTopology(const TriMeshView& m)
{
  MomentTopology t;
  t.open_edges = UnmatchedEdges(m, t.duplicated);
  return t;
}

bool IsClosedOriented(const TriMeshView& m)
{
  bool duplicated = false;
  return m.num_faces > 0 && UnmatchedEdges(m, duplicated).empty() && !duplicated;
}

MomentFrame ComputeMomentFrame(const TriMeshView& m,
  MomentDomain domain,
  const MomentTopology* topology)
{
  MomentFrame fr;
  if (m.num_faces == 0)
    throw InputError("moment alignment: the mesh has no triangles");
  const bool surface = domain == MomentDomain::Surface;
  fr.surface_moments = surface;
  const MomentTopology own = topology ? MomentTopology() : AnalyseMomentTopology(m);
  const MomentTopology& topo = topology ? *topology : own;
  const auto& open = topo.open_edges;
  fr.closed = open.empty() && !topo.duplicated;

  // Reference point: the vertex mean, for well-conditioned sums.
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < m.num_vertices; ++i)
    o += Vertex(m, static_cast<Index>(i));
  o /= static_cast<double>(std::max<std::size_t>(1, m.num_vertices));
  // Apex of the cones that close the holes (volume moments only).
  Eigen::Vector3d apex = Eigen::Vector3d::Zero();
  if (!surface && !open.empty())
  {
    for (const auto& [a, b] : open)
      apex += Vertex(m, a) + Vertex(m, b);
    apex /= static_cast<double>(2 * open.size());
    fr.closing_faces = open.size();
  }
  // Every triangle of the (closed) surface, shifted by `shift`.
  auto forEach = [&](const Eigen::Vector3d& shift, const auto& fn)
  {
    for (std::size_t f = 0; f < m.num_faces; ++f)
      fn(Vertex(m, m.tri[3 * f]) - shift,
        Vertex(m, m.tri[3 * f + 1]) - shift,
        Vertex(m, m.tri[3 * f + 2]) - shift);
    if (!surface)
      for (const auto& [a, b] : open)
        fn(Vertex(m, b) - shift, Vertex(m, a) - shift, apex - shift);
  };

  // Pass 1: mass and first moments.
  double mass = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  forEach(o,
    [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
    {
      const Element e = MakeElement(surface, a, b, c);
      mass += e.measure;
      first += e.measure * e.f1 * (a + b + c);
    });
  if (!surface && mass < 0)
  {
    // Inward-facing triangles: every signed integral changes sign together.
    fr.inward = true;
    mass = -mass;
    first = -first;
  }
  if (!(mass > 0))
    throw InputError("moment alignment: the mesh encloses no volume (flat or degenerate)");
  const Eigen::Vector3d centre = o + first / mass;
  const double sign = fr.inward ? -1.0 : 1.0;

  // Pass 2: central second-order tensor.
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  forEach(centre,
    [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
    {
      const Element e = MakeElement(surface, a, b, c);
      const Eigen::Vector3d s = a + b + c;
      C += sign * e.measure * e.tensor *
           (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    });
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  // Eigen sorts ascending; the axes go by decreasing eigenvalue.
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
  {
    R.row(r) = es.eigenvectors().col(2 - r).transpose();
    fr.eigenvalues[static_cast<std::size_t>(r)] = es.eigenvalues()[2 - r];
  }
  // Pass 3: third-order central moments along the axes.
  Eigen::Vector3d third = Eigen::Vector3d::Zero();
  forEach(centre,
    [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
    {
      const Element e = MakeElement(surface, a, b, c);
      const Eigen::Vector3d ra = R * a, rb = R * b, rc = R * c;
      for (int k = 0; k < 3; ++k)
        third[k] += sign * e.measure * e.f3 * H3(ra[k], rb[k], rc[k]);
    });
  for (int k = 0; k < 2; ++k)
    if (third[k] < 0)
    {
      R.row(k) = -R.row(k);
      third[k] = -third[k];
    }
  const Eigen::Vector3d e3 = R.row(0).transpose().cross(R.row(1).transpose());
  if (e3.dot(R.row(2).transpose()) < 0)
    third[2] = -third[2];
  R.row(2) = e3.transpose();

  fr.mass = mass;
  for (int k = 0; k < 3; ++k)
  {
    fr.centre[static_cast<std::size_t>(k)] = centre[k];
    for (int j = 0; j < 3; ++j)
      fr.axes[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] = R(k, j);
    fr.third[static_cast<std::size_t>(k)] = third[k];
    const double var = std::max(0.0, fr.eigenvalues[static_cast<std::size_t>(k)] / mass);
    fr.skewness[static_cast<std::size_t>(k)] =
      var > 0 ? third[k] / (mass * var * std::sqrt(var)) : 0.0;
  }
  return fr;
}
} // namespace meshmark
