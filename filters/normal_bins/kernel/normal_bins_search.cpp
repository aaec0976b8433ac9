// SPDX-License-Identifier: GPL-3.0-or-later
// The per-vertex search of the normal-bins embedding: the cost of a vertex
// position (two faces at a time), as nlopt minimises it, and the simplex
// algorithms by name.
#include "normal_bins_detail.h"

#include "geometry/mesh_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <stdexcept>

namespace meshmark
{
using namespace normal_bins_detail;
namespace
{
// Two doubles, for the cost's arithmetic on two faces at once: each lane
// computes exactly what the scalar expression would (IEEE operations, no
// contraction), so the result does not depend on this; only the divisions
// and square roots, two per instruction, are faster.
typedef double Pair __attribute__((vector_size(16)));

Pair Load(const double* p)
{
  Pair r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
void Store(double* p, Pair v)
{
  std::memcpy(p, &v, sizeof v);
}
Pair Sqrt(Pair a)
{
#if defined(__SSE2__)
  return reinterpret_cast<Pair>(_mm_sqrt_pd(reinterpret_cast<__m128d>(a)));
#else
  return Pair{ std::sqrt(a[0]), std::sqrt(a[1]) };
#endif
}

// Whether one of the face's candidate marked bins holds n in its cone.
bool InMarkedBin(const double* n, const FaceTerm& f, const SearchContext& s)
{
  const std::uint16_t *b = f.near_begin, *e = f.near_end;
  if (*b == kAllMarked)
  {
    b = s.all_marked->data();
    e = b + s.all_marked->size();
  }
  for (; b != e; ++b)
    if (Dot(n, s.layout->centres[*b].data()) >= s.cos_radius[*b])
      return true;
  return false;
}

// The faces' unit normals at p, two faces at a time, into s.normal: the
// normal of (p, q1, q2) divided by its length, which is 0 (and the normal
// not finite) for a degenerate face.
void FaceNormalsAt(const double* p, SearchContext& s)
{
  const std::size_t L = s.lanes;
  const double* c = s.corners.data();
  double* out = s.normal.data();
  const Pair px = { p[0], p[0] }, py = { p[1], p[1] }, pz = { p[2], p[2] };
  for (std::size_t k = 0; k < L; k += 2)
  {
    const Pair ux = Load(c + k) - px, uy = Load(c + L + k) - py, uz = Load(c + 2 * L + k) - pz;
    const Pair wx = Load(c + 3 * L + k) - px, wy = Load(c + 4 * L + k) - py,
               wz = Load(c + 5 * L + k) - pz;
    const Pair nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
    const Pair l = Sqrt(nx * nx + ny * ny + nz * nz);
    Store(out + k, nx / l);
    Store(out + L + k, ny / l);
    Store(out + 2 * L + k, nz / l);
    Store(out + 3 * L + k, l);
  }
}

} // namespace

namespace normal_bins_detail
{
std::array<double, 2> Map(const double* n, const NormalBinLayout& L, std::size_t b)
{
  return BinMap2D({ n[0], n[1], n[2] }, L.centres[b], L.frames[b], L.radii[b]);
}

BinFrame Rotated(const BinFrame& f, double cx, double cy)
{
  const double r = std::hypot(cx, cy);
  if (!(r > 0))
    return f;
  // New x axis u' = cos t u + sin t v with x'(com) = 0: cos t = cy / r, sin t = -cx / r.
  const double c = cy / r, s = -cx / r;
  BinFrame g;
  for (int k = 0; k < 3; ++k)
  {
    g.u[static_cast<std::size_t>(k)] =
      c * f.u[static_cast<std::size_t>(k)] + s * f.v[static_cast<std::size_t>(k)];
    g.v[static_cast<std::size_t>(k)] =
      -s * f.u[static_cast<std::size_t>(k)] + c * f.v[static_cast<std::size_t>(k)];
  }
  return g;
}

double Cost(const double* p, SearchContext& s)
{
  ++s.evaluations;
  const auto& o = *s.options;
  // First every face's constraints, which refuse the point outright (cost
  // 2), then the costs of the marked faces: the 2D maps (an arc tangent
  // each) are only computed for points every face accepts.
  FaceNormalsAt(p, s);
  const std::size_t L = s.lanes;
  const double* nrm = s.normal.data();
  const double* lim = s.limits.data();
  // Refused: a degenerate face, a turn past its limit, a marked face's
  // normal out of its bin (two faces at a time), or an unmarked face's
  // normal in a marked bin.
  bool refused = false;
  for (std::size_t k = 0; k < L; k += 2)
  {
    const Pair nx = Load(nrm + k), ny = Load(nrm + L + k), nz = Load(nrm + 2 * L + k);
    const Pair turn = nx * Load(lim + k) + ny * Load(lim + L + k) + nz * Load(lim + 2 * L + k);
    const Pair cc =
      nx * Load(lim + 4 * L + k) + ny * Load(lim + 5 * L + k) + nz * Load(lim + 6 * L + k);
    Store(s.cos_centre.data() + k, cc);
    const Pair len = Load(nrm + 3 * L + k), zero = { 0, 0 };
    const auto bad = !(len > zero) | (turn < Load(lim + 3 * L + k)) | (cc < Load(lim + 7 * L + k));
    if (bad[0] || bad[1])
    {
      refused = true;
      break;
    }
  }
  if (!refused)
    for (const std::size_t i : s.near_faces)
    {
      const double n[3] = { nrm[i], nrm[L + i], nrm[2 * L + i] };
      if (InMarkedBin(n, s.faces[i], s))
      {
        refused = true;
        break;
      }
    }
  if (refused)
    return 2;
  // The marked faces' maps (BinMap2D's arithmetic, its Dot(n, c) being
  // cos_centre, two at a time): x and the radius of the 2D point.
  const std::size_t M = s.marked.size();
  const double* fr = s.frame.data();
  for (std::size_t k = 0; k < M; k += 2)
  {
    const std::size_t a = s.marked[k], b = s.marked[k + 1];
    const Pair nx = { nrm[a], nrm[b] }, ny = { nrm[L + a], nrm[L + b] },
               nz = { nrm[2 * L + a], nrm[2 * L + b] };
    const Pair x = nx * Load(fr + k) + ny * Load(fr + M + k) + nz * Load(fr + 2 * M + k);
    const Pair y =
      nx * Load(fr + 3 * M + k) + ny * Load(fr + 4 * M + k) + nz * Load(fr + 5 * M + k);
    const Pair t = Sqrt(x * x + y * y);
    // The repeat that pads an odd count needs no arc tangent.
    const Pair angle = { std::atan2(t[0], s.cos_centre[a]),
      k + 1 < s.marked_faces ? std::atan2(t[1], s.cos_centre[b]) : 0.0 };
    const Pair sc = angle / Load(fr + 6 * M + k) / t;
    Pair q0 = x * sc, q1 = y * sc;
    for (int l = 0; l < 2; ++l)
      if (!(t[l] > 0))
        q0[l] = q1[l] = 0;
    Store(s.map.data() + k, q0);
    Store(s.map.data() + M + k, Sqrt(q0 * q0 + q1 * q1));
  }
  double worst = 0, sum = 0;
  int counted = 0;
  for (std::size_t k = 0; k < s.marked_faces; ++k)
  {
    const FaceTerm& f = s.faces[s.marked[k]];
    const double q0 = s.map[k], radius = s.map[M + k];
    const double diff = f.sign * (q0 - f.x0);
    const double c1 = std::fabs(radius - f.r0);
    double c2;
    if (std::fabs(diff) > o.delta_max)
      c2 = 2;
    else if (diff >= 0)
      c2 = o.delta_max - diff;
    else
      c2 = 1;
    const double c = o.w1 * c1 + o.w2 * c2;
    worst = std::max(worst, c);
    sum += c;
    ++counted;
  }
  return o.mean_cost ? (counted ? sum / counted : 0.0) : worst;
}

double NloptCost(unsigned, const double* x, double*, void* data)
{
  auto& s = *static_cast<SearchContext*>(data);
  if (std::memcmp(x, s.start, sizeof s.start) == 0)
    return s.start_cost;
  return Cost(x, s);
}

nlopt_algorithm ToNlopt(SimplexAlgorithm a)
{
  switch (a)
  {
    case SimplexAlgorithm::Subplex:
      return NLOPT_LN_SBPLX;
    case SimplexAlgorithm::Cobyla:
      return NLOPT_LN_COBYLA;
    case SimplexAlgorithm::Bobyqa:
      return NLOPT_LN_BOBYQA;
    case SimplexAlgorithm::Praxis:
      return NLOPT_LN_PRAXIS;
    case SimplexAlgorithm::NelderMead:
    default:
      return NLOPT_LN_NELDERMEAD;
  }
}

} // namespace normal_bins_detail

SimplexAlgorithm ParseSimplexAlgorithm(const std::string& name)
{
  if (name == "neldermead")
    return SimplexAlgorithm::NelderMead;
  if (name == "sbplx")
    return SimplexAlgorithm::Subplex;
  if (name == "cobyla")
    return SimplexAlgorithm::Cobyla;
  if (name == "bobyqa")
    return SimplexAlgorithm::Bobyqa;
  if (name == "praxis")
    return SimplexAlgorithm::Praxis;
  throw std::invalid_argument(
    "unknown optimiser '" + name + "' (neldermead, sbplx, cobyla, bobyqa, praxis)");
}

const char* SimplexAlgorithmName(SimplexAlgorithm a)
{
  switch (a)
  {
    case SimplexAlgorithm::Subplex:
      return "sbplx";
    case SimplexAlgorithm::Cobyla:
      return "cobyla";
    case SimplexAlgorithm::Bobyqa:
      return "bobyqa";
    case SimplexAlgorithm::Praxis:
      return "praxis";
    case SimplexAlgorithm::NelderMead:
    default:
      return "neldermead";
  }
}

} // namespace meshmark
