// SPDX-License-Identifier: GPL-3.0-or-later
// The surface-private reading of a suspect posed on the reference: each
// record sample's offset to the suspect's surface along its normal, and per
// patch the least-squares amplitude of its bump (with layers, the shared
// patches' amplitudes by a joint fit), weighed into soft values per bit.
#include "surface_private_detail.h"

#include "geometry/triangle_bvh.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace meshmark
{
using namespace surface_detail;
namespace
{
// Unknowns per first-layer patch: offset, amplitude and one per template.
constexpr int K = 2 + static_cast<int>(std::size(kSmoothingTemplates));
using Mat = Eigen::Matrix<double, K, K>;
using Vec = Eigen::Matrix<double, K, 1>;

// The fit of one reading: the samples' weights and offsets, the normal
// equations per first-layer patch, the shared unknowns of the other layers.
class PatchFit
{
public:
  PatchFit(const SurfacePrivateRecord& rec,
    const TriMeshView& posed,
    double max_offset,
    const ParallelFor& parallel)
    : Rec(rec)
    , P(rec.patches.centres.size())
    , L(rec.patches.layers)
    , Pl(P / L)
    , Q(P - Pl)
    , S(rec.samples.size() / 3)
    , A(Pl, Mat::Zero())
    , b(Pl, Vec::Zero())
    , dd(Pl, 0.0)
    , n(Pl, 0.0)
    , fitted(Pl, 0)
    , Ainv(Pl, Mat::Zero())
    , shared(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(Q)))
    , sharedVarUnit(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(Q)))
    , sharedCount(Q, 0.0)
    , theta(Pl, Vec::Zero())
    , rss(Pl, 0.0)
  {
    Measure(posed, max_offset, parallel);
  }

  // Per first-layer patch, the least squares d = c + beta w + sum gamma_t
  // template_t over its samples met (with layers, plus the shared betas of
  // the other layers' patches times their weights).
  std::size_t Accumulate()
  {
    std::size_t met = 0;
    for (std::size_t j = 0; j < S; ++j)
    {
      if (!Used(j))
        continue;
      ++met;
      const auto p = static_cast<std::size_t>(w[j].patch);
      const Vec x = Row(j);
      A[p] += x * x.transpose();
      b[p] += x * d[j];
      dd[p] += d[j] * d[j];
      n[p] += 1;
    }
    return met;
  }

  // The patches that can be fitted, with the inverse of their normal matrix.
  void Invert()
  {
    for (std::size_t p = 0; p < Pl; ++p)
    {
      if (n[p] < 2 * K)
        continue;
      // Scale the columns so that the solve is well conditioned whatever the
      // units; a template column that is all zero is left out.
      Vec scale;
      for (int k = 0; k < K; ++k)
        scale(k) = A[p](k, k) > 0 ? 1 / std::sqrt(A[p](k, k)) : 0.0;
      Mat As = scale.asDiagonal() * A[p] * scale.asDiagonal();
      for (int k = 0; k < K; ++k)
        if (scale(k) == 0)
          As(k, k) = 1;
      const Eigen::LDLT<Mat> ldlt(As);
      if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-9))
        continue;
      Ainv[p] = scale.asDiagonal() * ldlt.solve(Mat::Identity()) * scale.asDiagonal();
      fitted[p] = 1;
    }
  }

  // The other layers' betas: the normal equations of the joint fit with
  // every fitted patch's own unknowns eliminated (a Schur complement); then
  // each fitted patch's own unknowns given the shared ones.
  void SolveShared()
  {
    if (L == 1)
      return;
    Eigen::MatrixXd Sm =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(Q), static_cast<Eigen::Index>(Q));
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(Q));
    const auto cross = CrossTerms(Sm, rhs);
    for (std::size_t p = 0; p < Pl; ++p)
      for (const auto& [qa, ba] : cross[p])
      {
        const Vec t = Ainv[p] * ba;
        rhs(static_cast<Eigen::Index>(qa)) -= t.dot(b[p]);
        for (const auto& [qb, bb] : cross[p])
          Sm(static_cast<Eigen::Index>(qa), static_cast<Eigen::Index>(qb)) -= t.dot(bb);
      }
    SolveKept(Sm, rhs);
    for (std::size_t p = 0; p < Pl; ++p)
      for (const auto& [qa, ba] : cross[p])
        b[p] -= ba * shared(static_cast<Eigen::Index>(qa));
  }

  // Residual sum of squares per fitted patch (with layers: from the residuals).
  void Residuals()
  {
    for (std::size_t p = 0; p < Pl; ++p)
      if (fitted[p])
      {
        theta[p] = Ainv[p] * b[p];
        if (L == 1)
          rss[p] = std::max(0.0, dd[p] - theta[p].dot(b[p]));
      }
    if (L == 1)
      return;
    for (std::size_t j = 0; j < S; ++j)
    {
      if (!UsedFitted(j))
        continue;
      const auto p = static_cast<std::size_t>(w[j].patch);
      double e = d[j] - Row(j).dot(theta[p]);
      for (std::size_t l = 1; l < L; ++l)
        if (w[l * S + j].patch >= 0)
          e -= w[l * S + j].weight * shared(static_cast<Eigen::Index>(w[l * S + j].patch) -
                                            static_cast<Eigen::Index>(Pl));
      rss[p] += e * e;
    }
  }

  // The amplitudes weighed into soft values per bit (in units of the
  // embedding's amplitude); counts the patches read.
  std::vector<double> Soft(const PatchBits& pb, std::size_t& patches_read) const
  {
    const std::size_t N = Rec.bits;
    const double a =
      Rec.strength / 100 * Rec.reference.diagonal / std::sqrt(static_cast<double>(L));
    const double floor2 = 0.05 * a * 0.05 * a;
    std::vector<double> num(N, 0.0), den(N, 0.0);
    for (std::size_t p = 0; p < Pl; ++p)
    {
      if (!fitted[p])
        continue;
      const double varUnit = Ainv[p](1, 1); // of beta, per unit residual variance
      if (!(varUnit > 0) || !(1 / varUnit > 1e-3 * n[p]))
        continue;
      const double var2 = rss[p] / (n[p] - K);
      const double weight = 1 / varUnit / (var2 + floor2);
      num[pb.bit[p]] += pb.sign[p] * theta[p](1) * weight;
      den[pb.bit[p]] += weight;
      ++patches_read;
    }
    if (L > 1)
    {
      std::vector<double> qVar(Q, 0.0), qW(Q, 0.0);
      SharedVariances(qVar, qW);
      for (std::size_t qa = 0; qa < Q; ++qa)
      {
        const double varUnit = sharedVarUnit(static_cast<Eigen::Index>(qa));
        if (!(varUnit > 0) || !(1 / varUnit > 1e-3 * sharedCount[qa]) || !(qW[qa] > 0))
          continue;
        const double weight = 1 / varUnit / (qVar[qa] / qW[qa] + floor2);
        const std::size_t q = qa + Pl;
        num[pb.bit[q]] += pb.sign[q] * shared(static_cast<Eigen::Index>(qa)) * weight;
        den[pb.bit[q]] += weight;
        ++patches_read;
      }
    }
    std::vector<double> soft(N, 0.0);
    for (std::size_t i = 0; i < N; ++i)
      if (den[i] > 0)
        soft[i] = num[i] / den[i] / a;
    return soft;
  }

private:
  // Per sample, its weight in each layer and its offset along its normal
  // to the suspect's surface (NaN: not met within max_offset).
  void Measure(const TriMeshView& posed, double max_offset, const ParallelFor& parallel)
  {
    const TriangleBvh bvh(posed);
    w.resize(L * S);
    d.assign(S, std::numeric_limits<double>::quiet_NaN());
    parallel(0,
      (S + kBlock - 1) / kBlock,
      [&](std::size_t b0, std::size_t b1)
      {
        for (std::size_t j = b0 * kBlock; j < std::min(S, b1 * kBlock); ++j)
        {
          for (std::size_t l = 0; l < L; ++l)
            w[l * S + j] = WeightAt(Rec.patches, &Rec.samples[3 * j], l);
          const LineHit hit =
            bvh.NearestOnLine(&Rec.samples[3 * j], &Rec.normals[3 * j], max_offset);
          if (hit.face >= 0)
            d[j] = hit.t;
        }
      });
  }

  Vec Row(std::size_t j) const
  {
    const bool templated = Rec.templates.size() == std::size(kSmoothingTemplates);
    Vec x;
    x(0) = 1;
    x(1) = w[j].weight;
    for (int t = 0; t + 2 < K; ++t)
      x(t + 2) = templated ? Rec.templates[static_cast<std::size_t>(t)][j] : 0.0;
    return x;
  }
  bool Used(std::size_t j) const { return std::isfinite(d[j]) && w[j].patch >= 0; }
  bool UsedFitted(std::size_t j) const
  {
    return Used(j) && fitted[static_cast<std::size_t>(w[j].patch)];
  }

  // The joint fit's terms in the shared unknowns (Sm, rhs) and, per fitted
  // patch, its cross terms with the shared unknowns it meets.
  std::vector<std::vector<std::pair<std::size_t, Vec>>> CrossTerms(Eigen::MatrixXd& Sm,
    Eigen::VectorXd& rhs)
  {
    std::vector<std::vector<std::pair<std::size_t, Vec>>> cross(Pl);
    for (std::size_t j = 0; j < S; ++j)
    {
      if (!UsedFitted(j))
        continue;
      const auto p = static_cast<std::size_t>(w[j].patch);
      const Vec x = Row(j);
      for (std::size_t l = 1; l < L; ++l)
      {
        const PatchWeight& u = w[l * S + j];
        if (u.patch < 0 || !(u.weight > 0))
          continue;
        const std::size_t qa = static_cast<std::size_t>(u.patch) - Pl;
        sharedCount[qa] += 1;
        rhs(static_cast<Eigen::Index>(qa)) += u.weight * d[j];
        for (std::size_t m = 1; m < L; ++m)
        {
          const PatchWeight& v = w[m * S + j];
          if (v.patch >= 0 && v.weight > 0)
            Sm(static_cast<Eigen::Index>(qa),
              static_cast<Eigen::Index>(v.patch) - static_cast<Eigen::Index>(Pl)) +=
              u.weight * v.weight;
        }
        auto it = std::find_if(cross[p].begin(),
          cross[p].end(),
          [&](const std::pair<std::size_t, Vec>& e) { return e.first == qa; });
        if (it == cross[p].end())
        {
          cross[p].push_back({ qa, Vec::Zero() });
          it = cross[p].end() - 1;
        }
        it->second += x * u.weight;
      }
    }
    return cross;
  }

  // Solve for the shared unknowns met by enough samples.
  void SolveKept(const Eigen::MatrixXd& Sm, const Eigen::VectorXd& rhs)
  {
    std::vector<Eigen::Index> keep;
    for (std::size_t q = 0; q < Q; ++q)
      if (sharedCount[q] >= 2 * K &&
          Sm(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q)) > 0)
        keep.push_back(static_cast<Eigen::Index>(q));
    const auto k = static_cast<Eigen::Index>(keep.size());
    if (k == 0)
      return;
    Eigen::VectorXd scale(k);
    Eigen::MatrixXd Sk(k, k);
    Eigen::VectorXd rk(k);
    for (Eigen::Index i = 0; i < k; ++i)
      scale(i) =
        1 / std::sqrt(Sm(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(i)]));
    for (Eigen::Index i = 0; i < k; ++i)
    {
      rk(i) = scale(i) * rhs(keep[static_cast<std::size_t>(i)]);
      for (Eigen::Index jj = 0; jj < k; ++jj)
        Sk(i, jj) = scale(i) *
                    Sm(keep[static_cast<std::size_t>(i)], keep[static_cast<std::size_t>(jj)]) *
                    scale(jj);
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Sk);
    if (ldlt.info() == Eigen::Success && ldlt.rcond() > 1e-9)
    {
      const Eigen::VectorXd x = ldlt.solve(rk);
      const Eigen::MatrixXd inv = ldlt.solve(Eigen::MatrixXd::Identity(k, k));
      for (Eigen::Index i = 0; i < k; ++i)
      {
        const Eigen::Index q = keep[static_cast<std::size_t>(i)];
        shared(q) = scale(i) * x(i);
        sharedVarUnit(q) = inv(i, i) * scale(i) * scale(i);
      }
    }
  }

  // A shared patch's residual variance: its samples' patches', by weight.
  void SharedVariances(std::vector<double>& qVar, std::vector<double>& qW) const
  {
    for (std::size_t j = 0; j < S; ++j)
    {
      if (!UsedFitted(j))
        continue;
      const auto p = static_cast<std::size_t>(w[j].patch);
      for (std::size_t l = 1; l < L; ++l)
      {
        const PatchWeight& u = w[l * S + j];
        if (u.patch < 0 || !(u.weight > 0))
          continue;
        const std::size_t qa = static_cast<std::size_t>(u.patch) - Pl;
        qVar[qa] += u.weight * u.weight * rss[p] / (n[p] - K);
        qW[qa] += u.weight * u.weight;
      }
    }
  }

  const SurfacePrivateRecord& Rec;
  const std::size_t P, L, Pl, Q, S; // patches, layers, first-layer ones, shared, samples
  std::vector<PatchWeight> w;       // per layer and sample
  std::vector<double> d;            // per sample
  std::vector<Mat> A;
  std::vector<Vec> b;
  std::vector<double> dd, n;
  std::vector<char> fitted;
  std::vector<Mat> Ainv;
  Eigen::VectorXd shared, sharedVarUnit;
  std::vector<double> sharedCount;
  std::vector<Vec> theta;
  std::vector<double> rss;
};
} // namespace

SurfacePrivateReading SurfacePrivateRead(const TriMeshView& posed,
  const SurfacePrivateRecord& rec,
  const std::string& key,
  double max_offset,
  const ParallelFor& parallel)
{
  const PatchBits pb = RecordPatchBits(rec, key);
  SurfacePrivateReading out;
  out.soft.assign(rec.bits, 0.0);
  const std::size_t nv = posed.num_vertices;
  out.patch_of.assign(nv, -1);
  parallel(0,
    (nv + kBlock - 1) / kBlock,
    [&](std::size_t b0, std::size_t b1)
    {
      for (std::size_t v = b0 * kBlock; v < std::min(nv, b1 * kBlock); ++v)
        out.patch_of[v] = NearestCentre(rec.patches, &posed.xyz[3 * v], 0).first;
    });
  if (posed.num_faces == 0)
    return out;
  PatchFit fit(rec, posed, max_offset, parallel);
  out.samples_met = fit.Accumulate();
  fit.Invert();
  fit.SolveShared();
  fit.Residuals();
  out.soft = fit.Soft(pb, out.patches_read);
  return out;
}
} // namespace meshmark
