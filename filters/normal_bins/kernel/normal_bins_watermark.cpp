// SPDX-License-Identifier: GPL-3.0-or-later
#include "normal_bins_watermark.h"

#include "mesh/MeshMarkArrayNames.h"

#include "crypto/keyed_prf.h"
#include "geometry/mesh_geometry.h"
#include "mesh/mesh_topology.h"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <numeric>
#include <stdexcept>

namespace meshmark
{
namespace
{
constexpr double kDeg = M_PI / 180.0;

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

// One incident face of the vertex being optimised, with what its cost needs.
struct FaceTerm
{
  const double* q1; // the other corners, in the face's cyclic order after P
  const double* q2;
  double original[3];
  int bin = -1;          // marked bin (selected) or -1
  double sign = 0;       // +1 bit 1, -1 bit 0
  double x0 = 0, r0 = 0; // original 2D x and radius
  // An unmarked face that could enter a marked bin: the marked bins it
  // could enter (empty range: none).
  const std::uint16_t* near_begin = nullptr;
  const std::uint16_t* near_end = nullptr;
};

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

struct SearchContext
{
  const NormalBinLayout* layout;
  const std::vector<std::uint16_t>* all_marked; // the marked bins, in index order
  const NormalBinOptions* options;
  std::vector<FaceTerm> faces;
  double cos_alpha, cos_beta;
  std::vector<double> cos_radius;
  std::size_t evaluations = 0;
  // The point a search starts from and its cost: the optimiser evaluates
  // it again first.
  double start[3] = { 0, 0, 0 };
  double start_cost = 0;

  // Per face, lanes of an even count (the last face repeated): the other
  // corners' coordinates (q1 x, y, z, q2 x, y, z) and, at the point tried,
  // the normal (x, y, z) and its length.
  std::size_t lanes = 0;
  std::vector<double> corners; // 6 lanes-long slices
  std::vector<double> normal;  // 4 slices: x, y, z, length
  // Per face lane, the constraints: the original normal (x, y, z), the
  // least cosine of its turn (alpha unmarked, beta marked), the bin centre
  // (x, y, z; 0 unmarked) and the least cosine to it (the bin's radius;
  // -2 unmarked: no limit).
  std::vector<double> limits;          // 8 slices
  std::vector<std::size_t> near_faces; // unmarked faces that could enter a marked bin
  std::vector<double> cos_centre;
  // The marked faces (indices into faces, in order, an even count: the last
  // repeated), their bins' frames (u x, y, z, v x, y, z) and radii, and
  // scratch for their maps (x, radius).
  std::vector<std::size_t> marked;
  std::size_t marked_faces = 0; // without the repeat
  std::vector<double> frame;    // 7 marked-long slices: u, v, radius
  std::vector<double> map;      // 2 marked-long slices

  // The faces' corners as they are now, into `corners`.
  void LoadCorners()
  {
    const std::size_t L = lanes;
    for (std::size_t k = 0; k < L; ++k)
    {
      const FaceTerm& f = faces[std::min(k, faces.size() - 1)];
      for (int d = 0; d < 3; ++d)
      {
        corners[static_cast<std::size_t>(d) * L + k] = f.q1[d];
        corners[static_cast<std::size_t>(3 + d) * L + k] = f.q2[d];
      }
    }
  }
  // After faces is filled: the lanes, the marked list and their frames.
  void Prepare()
  {
    lanes = faces.size() + faces.size() % 2;
    corners.resize(6 * lanes);
    normal.resize(4 * lanes);
    cos_centre.resize(lanes);
    limits.resize(8 * lanes);
    near_faces.clear();
    for (std::size_t k = 0; k < lanes; ++k)
    {
      const std::size_t i = std::min(k, faces.size() - 1);
      const FaceTerm& f = faces[i];
      for (std::size_t d = 0; d < 3; ++d)
        limits[d * lanes + k] = f.original[d];
      if (f.bin < 0)
      {
        limits[3 * lanes + k] = cos_alpha;
        for (std::size_t d = 0; d < 3; ++d)
          limits[(4 + d) * lanes + k] = 0;
        limits[7 * lanes + k] = -2;
        if (k == i && f.near_begin != f.near_end)
          near_faces.push_back(i);
      }
      else
      {
        const auto b = static_cast<std::size_t>(f.bin);
        limits[3 * lanes + k] = cos_beta;
        for (std::size_t d = 0; d < 3; ++d)
          limits[(4 + d) * lanes + k] = layout->centres[b][d];
        limits[7 * lanes + k] = cos_radius[b];
      }
    }
    marked.clear();
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (faces[i].bin >= 0)
        marked.push_back(i);
    marked_faces = marked.size();
    if (marked.size() % 2)
      marked.push_back(marked.back());
    const std::size_t M = marked.size();
    frame.resize(7 * M);
    map.resize(2 * M);
    for (std::size_t k = 0; k < M; ++k)
    {
      const auto b = static_cast<std::size_t>(faces[marked[k]].bin);
      const BinFrame& fr = layout->frames[b];
      for (std::size_t d = 0; d < 3; ++d)
      {
        frame[d * M + k] = fr.u[d];
        frame[(3 + d) * M + k] = fr.v[d];
      }
      frame[6 * M + k] = layout->radii[b];
    }
    LoadCorners();
  }
};

// A face's candidate list holding only this: every marked bin.
constexpr std::uint16_t kAllMarked = 0xFFFF;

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

} // namespace

namespace
{
// Eligible without the survival preference: enough faces, clear of the
// bins to avoid.
void PlainEligibility(NormalBinLayout& L, const BinEligibility& e)
{
  const std::size_t nb = L.centres.size();
  L.eligible.assign(nb, 0);
  for (std::size_t b = 0; b < nb; ++b)
    L.eligible[b] = L.faces[b] >= std::max<std::size_t>(1, e.min_faces_plain);
  for (std::size_t b = 0; b < nb; ++b)
    for (std::size_t k = 0; k < e.avoid_centres.size(); ++k)
      if (AngleBetween(L.centres[b], e.avoid_centres[k]) < L.radii[b] + e.avoid_radii[k])
        L.eligible[b] = 0;
}
} // namespace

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

FaceNormals ComputeFaceNormals(const TriMeshView& m)
{
  FaceNormals r;
  r.normal = UnitFaceNormals(m, &r.area);
  return r;
}

std::vector<std::array<double, 2>> BinCentresOfMass(const FaceNormals& n,
  const std::vector<int>& face_bin,
  const NormalBinLayout& L,
  std::vector<std::size_t>* count)
{
  const std::size_t nb = L.centres.size();
  std::vector<std::array<double, 2>> com(nb, { 0.0, 0.0 });
  std::vector<double> weight(nb, 0.0);
  if (count)
    count->assign(nb, 0);
  for (std::size_t f = 0; f < face_bin.size(); ++f)
  {
    if (face_bin[f] < 0)
      continue;
    const auto b = static_cast<std::size_t>(face_bin[f]);
    const double w = L.area_weighted ? n.area[f] : 1.0;
    const auto q = Map(&n.normal[3 * f], L, b);
    com[b][0] += w * q[0];
    com[b][1] += w * q[1];
    weight[b] += w;
    if (count)
      ++(*count)[b];
  }
  for (std::size_t b = 0; b < nb; ++b)
    if (weight[b] > 0)
    {
      com[b][0] /= weight[b];
      com[b][1] /= weight[b];
    }
  return com;
}

NormalBinLayout MakeNormalBinLayout(const TriMeshView& m,
  const std::vector<Direction>& centres,
  const std::vector<double>& radii,
  bool area_weighted,
  bool equal_regions,
  const BinEligibility& e,
  const ParallelFor& parallel)
{
  if (centres.size() != radii.size() || centres.empty())
    throw std::invalid_argument("one radius per bin centre, at least one bin");
  NormalBinLayout L;
  L.centres = centres;
  L.radii = radii;
  L.area_weighted = area_weighted;
  L.frames.resize(centres.size());
  for (std::size_t b = 0; b < centres.size(); ++b)
    L.frames[b] = MakeBinFrame(centres[b]);
  const FaceNormals n = ComputeFaceNormals(m);
  const std::vector<int> bin = AssignToBins(n.normal, centres, radii, parallel);
  L.com = BinCentresOfMass(n, bin, L, &L.faces);
  if (equal_regions)
  {
    for (std::size_t b = 0; b < centres.size(); ++b)
      L.frames[b] = Rotated(L.frames[b], L.com[b][0], L.com[b][1]);
    L.com = BinCentresOfMass(n, bin, L, &L.faces);
  }
  const std::size_t nb = centres.size();
  PlainEligibility(L, e);
  if (!e.prefer_stable)
    return L;
  // Border share and roughness (mean turn of the face's normal to its edge
  // neighbours' normals) per bin.
  std::vector<double> border(nb, 0.0), rough(nb, 0.0);
  std::vector<double> face_rough(m.num_faces, 0.0);
  const FaceNeighbours neighbours = BuildFaceNeighbours(m);
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    for (const Index* g = neighbours.Begin(f); g != neighbours.End(f); ++g)
      face_rough[f] += std::acos(
        std::clamp(Dot(&n.normal[3 * f], &n.normal[3 * static_cast<std::size_t>(*g)]), -1.0, 1.0));
    if (const std::size_t k = neighbours.Count(f))
      face_rough[f] /= static_cast<double>(k);
  }
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    if (bin[f] < 0)
      continue;
    const auto b = static_cast<std::size_t>(bin[f]);
    const auto q = Map(&n.normal[3 * f], L, b);
    if (std::hypot(q[0], q[1]) > 0.85)
      border[b] += 1;
    rough[b] += face_rough[f];
  }
  std::vector<double> nonempty;
  for (std::size_t b = 0; b < nb; ++b)
    if (L.faces[b] > 0)
    {
      border[b] /= static_cast<double>(L.faces[b]);
      rough[b] /= static_cast<double>(L.faces[b]);
      nonempty.push_back(rough[b]);
    }
  double median = 0;
  if (!nonempty.empty())
  {
    std::nth_element(nonempty.begin(), nonempty.begin() + nonempty.size() / 2, nonempty.end());
    median = nonempty[nonempty.size() / 2];
  }
  for (std::size_t b = 0; b < nb; ++b)
    if (L.faces[b] < e.min_faces || border[b] > e.max_border_fraction ||
        rough[b] > e.max_roughness_ratio * median)
      L.eligible[b] = 0;
  return L;
}

NormalBinLayout MakeNormalBinLayoutFor(std::size_t m,
  const TriMeshView& oriented,
  const std::vector<Direction>& centres,
  const std::vector<double>& radii,
  bool area_weighted,
  bool equal_regions,
  BinEligibility e,
  bool* relaxed,
  const ParallelFor& parallel)
{
  if (relaxed)
    *relaxed = false;
  NormalBinLayout L =
    MakeNormalBinLayout(oriented, centres, radii, area_weighted, equal_regions, e, parallel);
  const auto eligible = static_cast<std::size_t>(
    std::count(L.eligible.begin(), L.eligible.end(), static_cast<unsigned char>(1)));
  if (eligible >= m || e.prefer_stable || e.min_faces_plain <= 1)
    return L;
  // Only the face count changes: the layout stays, its eligibility is redone.
  e.min_faces_plain = 1;
  PlainEligibility(L, e);
  if (relaxed)
    *relaxed = true;
  return L;
}

std::vector<std::size_t> SelectEligibleBins(const std::string& key,
  const std::vector<unsigned char>& eligible,
  std::size_t m)
{
  const auto p = KeyedStream(key, "normal-bin-selection").Permutation(eligible.size());
  std::vector<std::size_t> out;
  for (std::size_t b : p)
    if (out.size() < m && eligible[b])
      out.push_back(b);
  if (out.size() < m)
    throw std::invalid_argument("only " + std::to_string(out.size()) + " of " +
                                std::to_string(eligible.size()) + " bins can carry a bit, " +
                                std::to_string(m) +
                                " asked for: use fewer bits or more (or larger) bins");
  return out;
}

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

  // The constraints and what the cost needs of them.
  SearchContext s;
  s.layout = &L;
  s.all_marked = &allMarked;
  s.options = &o;
  const double scale = o.scale_constraints ? o.delta_max / 0.3 : 1.0;
  const double alpha = std::min(o.alpha_deg * scale, 89.0) * kDeg;
  const double beta = std::min(o.beta_deg * scale, 89.0) * kDeg;
  s.cos_alpha = std::cos(alpha);
  s.cos_beta = std::cos(beta);
  s.cos_radius.resize(nb);
  for (std::size_t b = 0; b < nb; ++b)
    s.cos_radius[b] = std::cos(L.radii[b]);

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
  double delta = o.search_range * scale * MeanEdgeLength(m);
  std::atomic<std::size_t> evaluations{ 0 };
  auto optimise = [&](std::size_t v, SearchContext& c, nlopt_opt opt)
  {
    double* P = &r.xyz[3 * v];
    // The faces around P, with the other corners in cyclic order after P.
    c.faces.clear();
    bool selfFace = false;
    for (Index k = vc.Begin(v); k < vc.End(v); ++k)
    {
      const auto f = static_cast<std::size_t>(vc.FaceAt(k));
      const auto at = static_cast<std::size_t>(vc.corner[static_cast<std::size_t>(k)]) % 3;
      FaceTerm t;
      t.q1 = &r.xyz[3 * m.tri[3 * f + (at + 1) % 3]];
      t.q2 = &r.xyz[3 * m.tri[3 * f + (at + 2) % 3]];
      std::copy(&n0.normal[3 * f], &n0.normal[3 * f] + 3, t.original);
      if (fc.bit[f] >= 0)
      {
        t.bin = bin0[f];
        t.sign = bits[static_cast<std::size_t>(fc.bit[f])] ? 1.0 : -1.0;
        t.x0 = fc.p0[f][0];
        t.r0 = fc.r0[f];
      }
      t.near_begin = fc.near_bins.data() + fc.near_start[f];
      t.near_end = fc.near_bins.data() + fc.near_start[f + 1];
      c.faces.push_back(t);
      if (t.q1 == P || t.q2 == P)
        selfFace = true;
    }
    c.Prepare();
    // The cost depends on P only (the other corners do not move while P
    // is optimised): a refinement starts from the cost the last one
    // reached, unless a face has P twice (then its corners move with P).
    double start_cost = Cost(P, c);
    for (int ref = 0; ref < o.refinements; ++ref)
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
        lo[k] = P[k] - delta;
        hi[k] = P[k] + delta;
        step[k] = 0.5 * delta;
      }
      nlopt_set_lower_bounds(opt, lo);
      nlopt_set_upper_bounds(opt, hi);
      nlopt_set_initial_step(opt, step);
      nlopt_set_xtol_abs1(opt, 1e-3 * delta);
      double best = start_cost;
      const nlopt_result res = nlopt_optimize(opt, x, &best);
      if (res < 0 || !(best < start_cost))
        break; // no improvement: keep P
      P[0] = x[0];
      P[1] = x[1];
      P[2] = x[2];
      start_cost = best;
    }
  };
  // What the next vertex's search reads of its faces, requested while the
  // current one is searched (the faces around a vertex lie anywhere in
  // memory; only the speed changes).
  auto prefetch = [&](std::size_t v)
  {
    for (Index k = vc.Begin(v); k < vc.End(v); ++k)
    {
      const auto f = static_cast<std::size_t>(vc.FaceAt(k));
      __builtin_prefetch(&m.tri[3 * f]);
      __builtin_prefetch(&n0.normal[3 * f]);
      __builtin_prefetch(&fc.bit[f]);
      __builtin_prefetch(&fc.p0[f]);
      __builtin_prefetch(&fc.near_start[f]);
    }
  };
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
              prefetch(group[i + 1]);
            optimise(group[i], c, opt);
          }
          nlopt_destroy(opt);
          evaluations += c.evaluations;
        });
    if (noOptimiser)
      throw std::runtime_error("nlopt could not create an optimiser (out of memory)");
    if (o.reduce_range)
      delta *= 0.5;
  }
  r.evaluations = evaluations.load();
  r.colours = groups.size();
  MeasureShifts(m, L, selected, bits, r, parallel);
  return r;
}

std::vector<std::pair<std::string, std::vector<int>>> FaceBinArrays(
  const std::vector<int>& face_bin,
  const std::vector<std::size_t>& selected,
  std::size_t num_bins)
{
  std::vector<int> bitOf(num_bins, -1);
  for (std::size_t i = 0; i < selected.size(); ++i)
    bitOf[selected[i]] = static_cast<int>(i);
  std::vector<int> bin(face_bin.size()), bit(face_bin.size(), -1);
  for (std::size_t f = 0; f < face_bin.size(); ++f)
  {
    bin[f] = face_bin[f];
    if (face_bin[f] >= 0)
      bit[f] = bitOf[static_cast<std::size_t>(face_bin[f])];
  }
  return { { names::BinId, std::move(bin) }, { names::BitIndex, std::move(bit) } };
}

NormalBinReading NormalBinRead(const TriMeshView& m,
  const NormalBinLayout& L,
  const std::vector<std::size_t>& selected,
  double delta_max)
{
  NormalBinReading r;
  const FaceNormals n = ComputeFaceNormals(m);
  r.face_bin = AssignToBins(n.normal, L.centres, L.radii);
  std::vector<std::size_t> count;
  const auto com = BinCentresOfMass(n, r.face_bin, L, &count);
  for (std::size_t b : selected)
  {
    r.faces.push_back(count[b]);
    r.soft.push_back(count[b] ? (com[b][0] - L.com[b][0]) / delta_max : 0.0);
  }
  return r;
}
} // namespace meshmark
