// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/registration.h"

#include "geometry/mesh_geometry.h"
#include "geometry/surface_sampling.h"
#include "geometry/triangle_bvh.h"
#include "geometry/volume_moments.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace meshmark
{
namespace
{
using Mat3 = Eigen::Matrix3d;
using Vec = Eigen::Vector3d;

struct Sim3
{
  double s = 1;
  Mat3 R = Mat3::Identity();
  Vec t = Vec::Zero();
  Vec Apply(const Vec& x) const { return s * (R * x) + t; }
  Vec Inverse(const Vec& y) const { return R.transpose() * (y - t) / s; }
};

// The similarity U (least squares, Umeyama) taking from[k] onto to[k] for
// the pairs k kept; U.s = 0 when the pairs are degenerate.
Sim3 FitSimilarity(const std::vector<Vec>& from,
  const std::vector<Vec>& to,
  const std::vector<std::size_t>& keep)
{
  Eigen::Matrix3Xd a(3, keep.size()), b(3, keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k)
  {
    a.col(static_cast<Eigen::Index>(k)) = from[keep[k]];
    b.col(static_cast<Eigen::Index>(k)) = to[keep[k]];
  }
  const Eigen::Matrix4d D = Eigen::umeyama(a, b, true);
  const Mat3 sR = D.block<3, 3>(0, 0);
  const double ds = std::cbrt(sR.determinant());
  Sim3 U;
  U.s = ds > 0 ? ds : 0;
  U.R = ds > 0 ? Mat3(sR / ds) : Mat3::Identity();
  U.t = D.block<3, 1>(0, 3);
  return U;
}

// U after T.
Sim3 Then(const Sim3& U, const Sim3& T)
{
  Sim3 N;
  N.s = U.s * T.s;
  N.R = U.R * T.R;
  N.t = U.s * (U.R * T.t) + U.t;
  return N;
}

Mat3 Rows(const std::array<std::array<double, 3>, 3>& a)
{
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m(r, c) = a[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  return m;
}

// The 24 rotations that permute and negate the coordinate axes, or only
// the 4 that negate pairs of axes.
std::vector<Mat3> AxisHypotheses(bool permutations)
{
  std::vector<Mat3> out;
  const int perms[6][3] = {
    { 0, 1, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 1, 0, 2 }, { 0, 2, 1 }, { 2, 1, 0 }
  };
  for (int p = 0; p < (permutations ? 6 : 1); ++p)
    for (int sg = 0; sg < 8; ++sg)
    {
      Mat3 q = Mat3::Zero();
      for (int r = 0; r < 3; ++r)
        q(r, perms[p][r]) = (sg >> r) & 1 ? -1.0 : 1.0;
      if (q.determinant() > 0)
        out.push_back(q);
    }
  return out;
}

// The wide search's suspect-side ICP: suspect samples, reference points
// (at most), iterations.
constexpr std::size_t kSuspectSamples = 128, kReferenceSide = 512;
constexpr int kSuspectSideIterations = 10;

struct IcpState
{
  Sim3 T;
  double residual = std::numeric_limits<double>::infinity(); // RMS of inliers (absolute)
  double inliers = 0;
  int iterations = 0;
  // The same pose measured with the lower-quartile trimming: the score that
  // ranks poses (a crop of half the copy leaves the median among the
  // reference points without a counterpart, where a wrong pose that
  // covers more of them looked better).
  double quartile_residual = std::numeric_limits<double>::infinity();
  double quartile_inliers = 0;
};

// ICP iterations from T; returns the state after `iterations` (or convergence).
IcpState Icp(const TriangleBvh& bvh,
  const RegistrationReference& ref,
  Sim3 T,
  int iterations,
  double trim,
  std::size_t stride,
  bool quartile_trim = false)
{
  // Every stride-th reference point (the coarse hypotheses need few).
  const std::size_t n = (ref.points.size() / 3 + stride - 1) / stride;
  std::vector<Vec> q(n), r(n);
  std::vector<double> d(n), sorted(n);
  IcpState st;
  // A hostile suspect: on a fan of faces around one point every query
  // tests most faces (a 10k-face fan took 19 s, 40k 100 s). A real mesh
  // tests a few dozen per query.
  constexpr std::size_t kFacesPerQuery = 2000, kSlack = 100000;
  std::size_t tried = 0, queries = 0;
  for (int it = 0; it <= iterations; ++it)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::size_t k = 3 * i * stride;
      r[i] = Vec(ref.points[k], ref.points[k + 1], ref.points[k + 2]);
      const Vec x = T.Inverse(r[i]);
      const ClosestHit h = bvh.Closest(x.data(), nullptr, 0, &tried);
      if (tried > kFacesPerQuery * ++queries + kSlack)
        throw std::invalid_argument(
          "the suspect mesh defeats the closest-point search of the registration (its queries "
          "test most of its faces: a fan of faces around one point?)");
      q[i] = T.Apply(Vec(h.point[0], h.point[1], h.point[2]));
      d[i] = (q[i] - r[i]).norm();
    }
    sorted = d;
    // Trimming relative to the median, or for the final polish to the lower
    // quartile (a crop leaves up to half the reference points without a
    // counterpart, so the median then lies among them: bunny00 cropped by
    // 50 % registered 0.13 % of the diagonal off; the quartile from the
    // start narrows the basin of a re-posed copy), but never below 0.2 % of
    // the diagonal: on a close match most pairs are still good.
    const std::size_t at = quartile_trim ? n / 4 : n / 2;
    std::nth_element(
      sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(at), sorted.end());
    const double cut = std::max(trim * sorted[at], 2e-3 * ref.diagonal);
    std::vector<std::size_t> keep;
    double ss = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (d[i] <= cut)
      {
        keep.push_back(i);
        ss += d[i] * d[i];
      }
    st.T = T;
    st.residual = keep.empty() ? std::numeric_limits<double>::infinity()
                               : std::sqrt(ss / static_cast<double>(keep.size()));
    st.inliers = static_cast<double>(keep.size()) / static_cast<double>(n);
    st.iterations = it;
    {
      std::nth_element(
        sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 4), sorted.end());
      const double qcut = std::max(trim * sorted[n / 4], 2e-3 * ref.diagonal);
      double qs = 0;
      std::size_t qn = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (d[i] <= qcut)
        {
          qs += d[i] * d[i];
          ++qn;
        }
      st.quartile_residual =
        qn == 0 ? std::numeric_limits<double>::infinity() : std::sqrt(qs / static_cast<double>(qn));
      st.quartile_inliers = static_cast<double>(qn) / static_cast<double>(n);
    }
    if (it == iterations || keep.size() < 4)
      break;
    const Sim3 U = FitSimilarity(q, r, keep);
    if (!(U.s > 0))
      break;
    const Sim3 N = Then(U, T);
    const double angle = Eigen::AngleAxisd(U.R).angle();
    const double move = U.t.norm() + std::fabs(U.s - 1) * ref.diagonal;
    T = N;
    if (angle < 1e-7 && move < 1e-7 * ref.diagonal)
    {
      st.T = T;
      iterations = it + 1; // one more pass to measure the final residual
    }
  }
  return st;
}
// ICP from the suspect's side, for the wide search: its surface samples xs
// paired with their nearest reference point. A cropped copy leaves every
// one of its points a counterpart, so its missing part does not drag the
// pose, as it drags the reference side's pairing from a far start (camel
// cropped by 30 %: its centroid 15 % of the diagonal off, its axes 20
// degrees). Point to point against the reference's samples: coarse only.
Sim3 SuspectSideIcp(const std::vector<Vec>& xs,
  const std::vector<Vec>& ref,
  Sim3 T,
  int iterations,
  double trim)
{
  const std::size_t n = xs.size();
  std::vector<Vec> src(n), dst(n);
  std::vector<double> d(n), sorted(n);
  for (int it = 0; it < iterations; ++it)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      src[i] = T.Apply(xs[i]);
      double best = std::numeric_limits<double>::infinity();
      for (const Vec& r : ref)
      {
        const double e = (r - src[i]).squaredNorm();
        if (e < best)
        {
          best = e;
          dst[i] = r;
        }
      }
      d[i] = std::sqrt(best);
    }
    sorted = d;
    std::nth_element(
      sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
    const double cut = trim * sorted[n / 2];
    std::vector<std::size_t> keep;
    for (std::size_t i = 0; i < n; ++i)
      if (d[i] <= cut)
        keep.push_back(i);
    if (keep.size() < 4)
      break;
    const Sim3 U = FitSimilarity(src, dst, keep);
    if (!(U.s > 0))
      break;
    T = Then(U, T);
  }
  return T;
}
} // namespace

RegistrationReference MakeRegistrationReference(const TriMeshView& m,
  std::size_t points,
  const MomentTopology* topology)
{
  if (m.num_faces == 0)
    throw std::invalid_argument("registration needs a mesh with faces");
  RegistrationReference ref;
  const MomentFrame f = ComputeMomentFrame(m, MomentDomain::Volume, topology);
  if (!(std::fabs(f.mass) > 0))
    throw std::invalid_argument("the mesh encloses no volume: no moment frame for registration");
  ref.centre = f.centre;
  ref.axes = f.axes;
  ref.eigenvalues = f.eigenvalues;
  ref.scale = std::cbrt(std::fabs(f.mass));
  ref.diagonal = BoundingBoxDiagonal(m.xyz, m.num_vertices);
  ref.points = SampleSurface(m, points, 0x5eed);
  return ref;
}

namespace
{
// Prefer many inliers, then a small residual.
double PoseScore(const IcpState& st)
{
  return st.quartile_residual / std::max(st.quartile_inliers, 1e-3);
}

// Indices of the states, best score first (ties in their order).
std::vector<std::size_t> ByScore(const std::vector<IcpState>& states)
{
  std::vector<std::size_t> order(states.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::stable_sort(order.begin(),
    order.end(),
    [&](std::size_t a, std::size_t b) { return PoseScore(states[a]) < PoseScore(states[b]); });
  return order;
}

// Close principal moments (relative gap under 15 %) make the axis order
// unstable: then every axis order is tried.
bool MomentsClose(const RegistrationReference& ref)
{
  bool close = false;
  for (int k = 0; k < 2; ++k)
  {
    const double a = ref.eigenvalues[static_cast<std::size_t>(k)];
    const double b = ref.eigenvalues[static_cast<std::size_t>(k + 1)];
    if (std::fabs(a - b) < 0.15 * std::max(std::fabs(a), std::fabs(b)))
      close = true;
  }
  return close;
}

// The suspect's and the reference's moment frames, and the scale between.
struct Frames
{
  Mat3 As, Ao;
  Vec cs, co;
  double s;
  // The pose taking the suspect's frame to the reference's, with the
  // reference's axes turned by W and the suspect's permuted by Q.
  Sim3 Pose(const Mat3& W, const Mat3& Q) const
  {
    Sim3 T;
    T.s = s;
    T.R = Ao.transpose() * W * Q * As;
    T.t = co - T.s * (T.R * cs);
    return T;
  }
};

// No pose fits: the moments moved too far (a large crop turns the principal
// axes). Every axis order and sign, each also turned by 45 degrees about
// one of the axes, from the centres; the best few refined in full, and
// `fine` replaced by the best of them if it scores better. Returns the
// number of poses tried.
std::size_t WideSearch(const TriMeshView& m,
  const TriangleBvh& bvh,
  const RegistrationReference& ref,
  const RegistrationOptions& o,
  const Frames& fr,
  IcpState& fine)
{
  const auto all = AxisHypotheses(true);
  std::vector<Mat3> tilts{ Mat3::Identity() };
  for (int axis = 0; axis < 3; ++axis)
    for (double a : { -M_PI / 4, M_PI / 4 })
      tilts.push_back(Eigen::AngleAxisd(a, Vec::Unit(axis)).toRotationMatrix());
  std::vector<IcpState> wide;
  std::vector<Vec> xs, refSide;
  {
    const std::vector<double> sx = SampleSurface(m, kSuspectSamples, 0x5eed);
    for (std::size_t i = 0; i + 2 < sx.size(); i += 3)
      xs.emplace_back(sx[i], sx[i + 1], sx[i + 2]);
    const std::size_t stride = std::max<std::size_t>(1, ref.points.size() / 3 / kReferenceSide);
    for (std::size_t i = 0; 3 * i * stride + 2 < ref.points.size(); ++i)
      refSide.emplace_back(
        ref.points[3 * i * stride], ref.points[3 * i * stride + 1], ref.points[3 * i * stride + 2]);
  }
  for (const Mat3& Q : all)
    for (const Mat3& W : tilts)
    {
      const Sim3 T = fr.Pose(W, Q);
      wide.push_back(Icp(bvh, ref, T, o.coarse_iterations, o.trim, o.coarse_stride));
      if (!xs.empty())
        wide.push_back(Icp(bvh,
          ref,
          SuspectSideIcp(xs, refSide, T, kSuspectSideIterations, o.trim),
          o.coarse_iterations,
          o.trim,
          o.coarse_stride,
          true));
    }
  const std::vector<std::size_t> w = ByScore(wide);
  for (std::size_t i = 0; i < std::min<std::size_t>(w.size(), o.refined_poses); ++i)
  {
    IcpState st = Icp(bvh, ref, wide[w[i]].T, o.max_iterations, o.trim, 1, true);
    if (PoseScore(st) < PoseScore(fine))
      fine = st;
  }
  return wide.size();
}

RegistrationResult ResultOf(const IcpState& fine,
  const RegistrationReference& ref,
  std::size_t tried)
{
  RegistrationResult r;
  r.hypotheses = static_cast<int>(tried);
  r.iterations = fine.iterations;
  r.scale = fine.T.s;
  r.residual = fine.residual / ref.diagonal;
  r.inlier_fraction = fine.inliers;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
      r.matrix[static_cast<std::size_t>(4 * i + j)] = fine.T.s * fine.T.R(i, j);
    r.matrix[static_cast<std::size_t>(4 * i + 3)] = fine.T.t(i);
  }
  r.matrix[15] = 1;
  return r;
}
} // namespace

RegistrationTarget::RegistrationTarget(const TriMeshView& m)
  : Mesh(m)
{
  if (m.num_faces == 0)
    throw std::invalid_argument("the suspect mesh has no faces");
  const MomentFrame f = ComputeMomentFrame(m);
  if (!(std::fabs(f.mass) > 0))
    throw std::invalid_argument("the suspect mesh encloses no volume: no moment frame");
  Centre = f.centre;
  Axes = f.axes;
  Volume = f.mass;
  Bvh = std::make_unique<TriangleBvh>(m);
}

RegistrationTarget::~RegistrationTarget() = default;

RegistrationResult RegisterToReference(const TriMeshView& m,
  const RegistrationReference& ref,
  const RegistrationOptions& o)
{
  if (m.num_faces == 0)
    throw std::invalid_argument("the suspect mesh has no faces");
  if (ref.points.size() < 12)
    throw std::invalid_argument("the registration reference has too few points");
  const RegistrationTarget target(m);
  return RegisterToReference(target, ref, o);
}

RegistrationResult RegisterToReference(const RegistrationTarget& target,
  const RegistrationReference& ref,
  const RegistrationOptions& o)
{
  if (ref.points.size() < 12)
    throw std::invalid_argument("the registration reference has too few points");
  const TriMeshView& m = target.Mesh;
  const TriangleBvh& bvh = *target.Bvh;
  const Frames fr{ Rows(target.Axes),
    Rows(ref.axes),
    Vec(target.Centre[0], target.Centre[1], target.Centre[2]),
    Vec(ref.centre[0], ref.centre[1], ref.centre[2]),
    ref.scale / std::cbrt(std::fabs(target.Volume)) };
  const auto hyps = AxisHypotheses(MomentsClose(ref));
  // The moment frames' poses, and the copy's own pose: a copy handed out
  // and then cropped keeps the original's pose, while its moments (and the
  // scale from its volume) move with the crop (bunny00 cropped by 30 %:
  // the moment poses converged 1.6 % of the diagonal off).
  std::vector<IcpState> coarse;
  for (std::size_t h = 0; h <= hyps.size(); ++h)
  {
    Sim3 T;
    if (h < hyps.size())
    {
      T.s = fr.s;
      T.R = fr.Ao.transpose() * hyps[h] * fr.As;
      T.t = fr.co - fr.s * (T.R * fr.cs);
    }
    else
    {
      T.s = 1;
      T.R = Mat3::Identity();
      T.t = Vec::Zero();
    }
    // The copy's own pose is searched with the quartile trimming: a copy
    // cropped by half keeps its pose, but the median pairs of the other
    // trimming lie in the missing half and pull it away.
    coarse.push_back(
      Icp(bvh, ref, T, o.coarse_iterations, o.trim, o.coarse_stride, h == hyps.size()));
  }
  const auto own = [&](std::size_t i) { return i == hyps.size(); };
  // The best few coarse poses are refined in full and the best refined one
  // is kept (after a crop the right pose can score second after the coarse
  // iterations): the best refined; the next ones only when it does not fit
  // (each full refinement costs as much as the rest: the dragon's
  // extraction took 3.7 s against 1.6 s when three were always refined).
  const std::vector<std::size_t> order = ByScore(coarse);
  const double fits = o.retry_residual * ref.diagonal;
  IcpState fine = Icp(bvh, ref, coarse[order[0]].T, o.max_iterations, o.trim, 1, own(order[0]));
  for (std::size_t i = 1; i < std::min<std::size_t>(order.size(), o.refined_poses); ++i)
  {
    if (fine.residual <= fits)
      break;
    IcpState st = Icp(bvh, ref, coarse[order[i]].T, o.max_iterations, o.trim, 1, own(order[i]));
    if (PoseScore(st) < PoseScore(fine))
      fine = st;
  }
  std::size_t tried = coarse.size();
  if (fine.residual > fits)
    tried += WideSearch(m, bvh, ref, o, fr, fine);
  // The polish: the chosen pose refined with the quartile trimming, then
  // measured with the median one (residual and inliers decide whether the
  // copy matches the record: the quartile's would pass another model).
  const int fineIterations = fine.iterations;
  const IcpState polished = Icp(bvh, ref, fine.T, o.max_iterations, o.trim, 1, true);
  fine = Icp(bvh, ref, polished.T, 0, o.trim, 1);
  fine.iterations = fineIterations + polished.iterations;
  return ResultOf(fine, ref, tried);
}

} // namespace meshmark
