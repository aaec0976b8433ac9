// SPDX-License-Identifier: GPL-3.0-or-later
#include "geodesic_watermark.h"

#include "mesh/vec3.h"

#include "crypto/keyed_prf.h"
#include "geometry/mesh_geometry.h"
#include "geometry/triangle_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>

namespace meshmark
{
namespace
{
// The distance field over the surface, d linear over each triangle: per
// triangle its sorted corner values and its area.
struct SublevelAreas
{
  std::vector<std::array<double, 3>> value;
  std::vector<double> area;
  double total = 0;

  SublevelAreas(const TriMeshView& m, const std::vector<double>& d)
  {
    value.reserve(m.num_faces);
    area.reserve(m.num_faces);
    for (std::size_t f = 0; f < m.num_faces; ++f)
    {
      const Index* tri = m.tri + 3 * f;
      std::array<double, 3> v = { d[static_cast<std::size_t>(tri[0])],
        d[static_cast<std::size_t>(tri[1])],
        d[static_cast<std::size_t>(tri[2])] };
      if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])))
        continue;
      std::sort(v.begin(), v.end());
      const Vec3 n = TriangleNormal(m.xyz + 3 * tri[0], m.xyz + 3 * tri[1], m.xyz + 3 * tri[2]);
      value.push_back(v);
      area.push_back(0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]));
      total += area.back();
    }
  }

  // Face f's area below t: the area of {x in f : d(x) < t}.
  double Term(std::size_t f, double t) const
  {
    const auto& v = value[f];
    if (t <= v[0])
      return 0;
    double frac;
    if (t >= v[2])
      frac = 1;
    else if (t <= v[1])
      frac = (t - v[0]) * (t - v[0]) / ((v[1] - v[0]) * (v[2] - v[0]));
    else
      frac = 1 - (v[2] - t) * (v[2] - t) / ((v[2] - v[0]) * (v[2] - v[1]));
    return area[f] * frac;
  }

  // Area of {x : d(x) < t}, summed in face order.
  double Below(double t) const
  {
    double sum = 0;
    for (std::size_t f = 0; f < value.size(); ++f)
      if (t > value[f][0])
        sum += Term(f, t);
    return sum;
  }

  // Distance below which the fraction `level` of the area lies (bisection
  // on the continuous, increasing sublevel area). Each step needs only
  // whether Below(mid) lies under level * total: the faces wholly below
  // the bracket [lo, hi] count their area, those wholly above nothing, so
  // only the faces straddling the bracket are evaluated, and the bracket
  // halves every step. That sum is in another order than Below's, so it
  // decides only when it is clear of the target by more than its rounding
  // can move it; otherwise Below itself decides. The steps, and so the
  // result, are those of the bisection on Below alone.
  double Quantile(double lo, double hi, double level) const
  {
    const double target = level * total;
    // Each addition rounds by at most eps/2 times the partial sum (<= total),
    // so either order's sum lies within faces * eps/2 * total of the exact
    // one; four times the faces' count of eps * total is a safe margin.
    const double margin =
      4.0 * static_cast<double>(value.size() + 1) * std::numeric_limits<double>::epsilon() * total;
    std::vector<std::uint32_t> straddling;
    straddling.reserve(value.size());
    double whole = 0; // area of the faces wholly below lo
    for (std::size_t f = 0; f < value.size(); ++f)
      if (value[f][2] <= lo)
        whole += area[f];
      else if (value[f][0] < hi)
        straddling.push_back(static_cast<std::uint32_t>(f));
    for (int it = 0; it < 48; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      double sum = whole;
      for (std::uint32_t f : straddling)
        sum += Term(f, mid);
      bool below;
      if (sum < target - margin)
        below = true;
      else if (sum > target + margin)
        below = false;
      else
        below = Below(mid) < target;
      if (below)
        lo = mid;
      else
        hi = mid;
      // Faces now wholly below lo or wholly above hi leave the list.
      std::size_t k = 0;
      for (std::uint32_t f : straddling)
      {
        if (value[f][2] <= lo)
          whole += area[f];
        else if (value[f][0] < hi)
          straddling[k++] = f;
      }
      straddling.resize(k);
    }
    return 0.5 * (lo + hi);
  }
};
} // namespace

double MaxGeodesicStrength(HistogramStatistic statistic)
{
  return statistic == HistogramStatistic::Mean ? 0.5 : 1.0;
}

GeodesicStrips BuildGeodesicStrips(const std::vector<double>& d,
  std::size_t num_strips,
  double trim,
  const TriMeshView* surface,
  bool equal_area)
{
  GeodesicStrips s;
  s.num_strips = num_strips;
  s.strip_of.assign(d.size(), -1);
  std::vector<Index> finite;
  finite.reserve(d.size());
  for (std::size_t i = 0; i < d.size(); ++i)
    if (std::isfinite(d[i]))
      finite.push_back(static_cast<Index>(i));
  if (finite.size() < 2 || num_strips == 0)
    return s;
  // Order by (distance, index): ranks are unambiguous.
  auto less = [&](Index a, Index b)
  {
    const double da = d[static_cast<std::size_t>(a)], db = d[static_cast<std::size_t>(b)];
    return da < db || (da == db && a < b);
  };
  const std::size_t n = finite.size();
  const double t = std::clamp(trim, 0.0, 0.49);
  if (surface)
  {
    const auto mm = std::minmax_element(finite.begin(), finite.end(), less);
    const double lo = d[static_cast<std::size_t>(*mm.first)];
    const double hi = d[static_cast<std::size_t>(*mm.second)];
    const SublevelAreas areas(*surface, d);
    const std::size_t nb = equal_area ? num_strips + 1 : 2;
    for (std::size_t k = 0; k < nb; ++k)
      s.bounds.push_back(areas.Quantile(
        lo, hi, t + (1 - 2 * t) * static_cast<double>(k) / static_cast<double>(nb - 1)));
    s.dmin = s.bounds.front();
    s.dmax = s.bounds.back();
    if (!equal_area)
      s.bounds.clear();
    // The vertices nearest the two ends are the ones kept in place.
    s.vmin = s.vmax = finite.front();
    for (Index v : finite)
    {
      const double dv = d[static_cast<std::size_t>(v)];
      if (std::fabs(dv - s.dmin) < std::fabs(d[static_cast<std::size_t>(s.vmin)] - s.dmin))
        s.vmin = v;
      if (std::fabs(dv - s.dmax) < std::fabs(d[static_cast<std::size_t>(s.vmax)] - s.dmax))
        s.vmax = v;
    }
  }
  else
  {
    const std::size_t cut = static_cast<std::size_t>(std::floor(t * static_cast<double>(n)));
    const std::size_t lo = cut, hi = n - 1 - cut;
    std::nth_element(
      finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(lo), finite.end(), less);
    s.vmin = finite[lo];
    std::nth_element(
      finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(hi), finite.end(), less);
    s.vmax = finite[hi];
    s.dmin = d[static_cast<std::size_t>(s.vmin)];
    s.dmax = d[static_cast<std::size_t>(s.vmax)];
  }
  if (!(s.dmax > s.dmin))
    return s;
  if (s.bounds.size() != num_strips + 1)
  {
    s.bounds.resize(num_strips + 1);
    for (std::size_t k = 0; k <= num_strips; ++k)
      s.bounds[k] =
        s.dmin + (s.dmax - s.dmin) * static_cast<double>(k) / static_cast<double>(num_strips);
  }
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > s.dmin && d[i] < s.dmax)
    {
      const auto it = std::upper_bound(s.bounds.begin(), s.bounds.end(), d[i]);
      const long b = static_cast<long>(it - s.bounds.begin()) - 1;
      s.strip_of[i] = static_cast<int>(std::clamp(b, 0L, static_cast<long>(num_strips) - 1));
    }
  return s;
}

std::vector<std::size_t> GeodesicStripAssignment(const std::string& key, std::size_t num_bits)
{
  return KeyedStream(key, "geodesic-strip-assignment").Permutation(num_bits);
}

namespace
{
// Vertices of each strip, in index order.
std::vector<std::vector<Index>> StripMembers(const GeodesicStrips& s)
{
  std::vector<std::vector<Index>> m(s.num_strips);
  for (std::size_t i = 0; i < s.strip_of.size(); ++i)
    if (s.strip_of[i] >= 0)
      m[static_cast<std::size_t>(s.strip_of[i])].push_back(static_cast<Index>(i));
  return m;
}

void MappingValues(const std::vector<double>& d,
  const GeodesicStrips& s,
  std::size_t b,
  const std::vector<Index>& members,
  HistogramStatistic stat,
  std::vector<double>& y)
{
  y.resize(members.size());
  for (std::size_t j = 0; j < members.size(); ++j)
    y[j] = MappingValue(
      stat, NormaliseInBin(stat, d[static_cast<std::size_t>(members[j])], s.Lower(b), s.Upper(b)));
}

double Dist(const double* a, const double* b)
{
  return std::sqrt(Dist2(a, b));
}

// The vertex placement of one pass, from the original coordinates.
struct Placement
{
  const TriMeshView& mesh;
  const GeodesicOptions& o;
  const VertexCorners& corners; // vertex -> corners (the marching's table)
  std::vector<double> min_edge; // shortest original edge at each vertex
  TriangleBvh bvh;              // the original surface

  Placement(const TriMeshView& m, const VertexCorners& c, const GeodesicOptions& opt)
    : mesh(m)
    , o(opt)
    , corners(c)
    , bvh(m)
  {
    const std::size_t n = m.num_vertices;
    min_edge.assign(n, std::numeric_limits<double>::infinity());
    for (std::size_t f = 0; f < m.num_faces; ++f)
      for (int k = 0; k < 3; ++k)
      {
        const Index a = m.tri[3 * f + k], b = m.tri[3 * f + (k + 1) % 3];
        const double l = Dist(m.xyz + 3 * a, m.xyz + 3 * b);
        min_edge[static_cast<std::size_t>(a)] = std::min(min_edge[static_cast<std::size_t>(a)], l);
        min_edge[static_cast<std::size_t>(b)] = std::min(min_edge[static_cast<std::size_t>(b)], l);
      }
  }

  // Closest point to q on the original surface (q near vertex v: its
  // faces are tried first).
  void Project(Index v, const double* q, double* out) const
  {
    const auto vi = static_cast<std::size_t>(v);
    const Index b = corners.Begin(vi), e = corners.End(vi);
    constexpr Index kLocal = 32;
    Index local[kLocal];
    std::vector<Index> many;
    Index* faces = local;
    if (e - b > kLocal)
    {
      many.resize(static_cast<std::size_t>(e - b));
      faces = many.data();
    }
    for (Index j = b; j < e; ++j)
      faces[j - b] = corners.FaceAt(j);
    const ClosestHit h = bvh.Closest(q, faces, static_cast<std::size_t>(e - b));
    std::copy(h.point.begin(), h.point.end(), out);
  }

  // True when no triangle around v flips (against its original normal)
  // with v at p and the neighbours where they are now.
  bool NoFlip(Index v, const double* p, const std::vector<double>& cur) const
  {
    for (Index j = corners.Begin(static_cast<std::size_t>(v));
         j < corners.End(static_cast<std::size_t>(v));
         ++j)
    {
      const Index* t = mesh.tri + 3 * corners.FaceAt(j);
      const double* now[3];
      for (int k = 0; k < 3; ++k)
        now[k] = t[k] == v ? p : cur.data() + 3 * t[k];
      const Vec3 n0 = TriangleNormal(mesh.xyz + 3 * t[0], mesh.xyz + 3 * t[1], mesh.xyz + 3 * t[2]);
      const Vec3 n1 = TriangleNormal(now[0], now[1], now[2]);
      const double dot = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
      const double l0 = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
      const double l1 = std::sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]);
      // A flip, a triangle turned far from its normal, or one squeezed to a
      // sliver (under a quarter of its area) is refused.
      if (!(dot > 0.5 * l0 * l1) || !(l1 > 0.25 * l0))
        return false;
    }
    return true;
  }
};
} // namespace

std::vector<double> StripSoftValues(const std::vector<double>& d,
  const GeodesicStrips& s,
  const GeodesicOptions& o)
{
  std::vector<double> soft(s.num_strips, 0.0);
  if (!(s.dmax > s.dmin))
    return soft;
  const auto members = StripMembers(s);
  std::vector<double> y;
  for (std::size_t b = 0; b < s.num_strips; ++b)
  {
    MappingValues(d, s, b, members[b], o.statistic, y);
    soft[b] = SoftStatistic(o.statistic, y.data(), nullptr, y.size(), o.strength);
  }
  return soft;
}

GeodesicExtractResult GeodesicExtract(const TriMeshView& mesh,
  const SurfacePoint& source,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& o)
{
  FastMarching fm(mesh, o.unfold_obtuse);
  return GeodesicExtract(fm, mesh, source, assignment, o);
}

GeodesicExtractResult GeodesicExtract(FastMarching& fm,
  const TriMeshView& mesh,
  const SurfacePoint& source,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& o)
{
  const std::size_t nstrips = assignment.size();
  if (nstrips == 0)
    throw std::invalid_argument("geodesic extraction: no bits");
  GeodesicExtractResult r;
  r.distance = fm.Distances(source);
  const GeodesicStrips s = BuildGeodesicStrips(r.distance, nstrips, o.trim, &mesh, o.equal_area);
  const auto soft = StripSoftValues(r.distance, s, o);
  r.soft.resize(nstrips);
  for (std::size_t i = 0; i < nstrips; ++i)
    r.soft[i] = soft[assignment[i]];
  r.strip_of = s.strip_of;
  r.strip_width = (s.dmax - s.dmin) / static_cast<double>(nstrips);
  return r;
}

// GeodesicEmbed's first pass: at least 4 vertices per strip, on the
// source's connected component (the only one the front reaches); throws
// InputError otherwise. Returns the vertices the front does not reach.
std::size_t CheckReach(const std::vector<double>& d0, const GeodesicStrips& s, std::size_t nstrips)
{
  std::size_t inStrips = 0, unreachable = 0;
  for (std::size_t i = 0; i < d0.size(); ++i)
  {
    inStrips += s.strip_of[i] >= 0;
    unreachable += !std::isfinite(d0[i]);
  }
  if (inStrips < 4 * nstrips)
    throw InputError(
      "only " + std::to_string(inStrips) + " of " + std::to_string(d0.size()) +
      " vertices lie in the strips the front from the source reaches" +
      (unreachable ? " (" + std::to_string(unreachable) + " lie on other connected components)"
                   : std::string()) +
      ": too few for " + std::to_string(nstrips) + " strips");
  return unreachable;
}

// Each pass's goal: per vertex in a strip, the distance the histogram
// mapping of its strip gives it (NaN outside the strips), the strip's
// statistic pushed to neutral +- boost x strength toward its bit.
std::vector<double> StripTargets(const std::vector<double>& d0,
  const GeodesicStrips& s,
  const std::vector<std::vector<Index>>& members,
  const std::vector<int>& wanted,
  const std::vector<double>& boost,
  const GeodesicOptions& o)
{
  const double neutral = NeutralStatistic(o.statistic);
  std::vector<double> target(d0.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> y;
  for (std::size_t b = 0; b < members.size(); ++b)
  {
    MappingValues(d0, s, b, members[b], o.statistic, y);
    if (y.size() < 2)
      continue;
    const double goal = neutral + wanted[b] * boost[b] * StatisticScale(o.statistic, o.strength);
    const MappingSolution sol = SolveMappingExponent(y.data(), nullptr, y.size(), goal);
    for (const Index v : members[b])
    {
      const double x =
        NormaliseInBin(o.statistic, d0[static_cast<std::size_t>(v)], s.Lower(b), s.Upper(b));
      target[static_cast<std::size_t>(v)] =
        DenormaliseInBin(o.statistic, MapNormalised(x, sol.k), s.Lower(b), s.Upper(b));
    }
  }
  return target;
}

// After a pass: what each vertex missed, as a fraction of its strip in the
// result's strips sW (the ones the blind reading uses) against the
// fraction wanted in the original's s, added to its correction, bounded.
void UpdateCorrection(const std::vector<double>& target,
  const std::vector<double>& dW,
  const GeodesicStrips& s,
  const GeodesicStrips& sW,
  const GeodesicOptions& o,
  std::vector<double>& correction)
{
  const double width = (s.dmax - s.dmin) / static_cast<double>(s.num_strips);
  // The correction may not exceed the mark itself (a strip width times
  // the strength): at small strengths it would otherwise chase the
  // marching's own noise and move vertices more than the mark needs.
  const double budget = std::min(0.5, 2 * o.strength) * width;
  // What each vertex missed, as a fraction of its strip in the result's
  // strips (the ones the blind reading uses) against the fraction wanted.
  for (std::size_t i = 0; i < target.size(); ++i)
    if (!std::isnan(target[i]) && std::isfinite(dW[i]))
    {
      const auto b = static_cast<std::size_t>(s.strip_of[i]);
      const double wR = sW.Upper(b) - sW.Lower(b), w0 = s.Upper(b) - s.Lower(b);
      const double miss = ((target[i] - s.Lower(b)) / w0 - (dW[i] - sW.Lower(b)) / wR) * wR;
      correction[i] = std::clamp(correction[i] + miss, -budget, budget);
    }
}

namespace
{
// The placement of one pass, in front order: each vertex the front reaches
// moved along the front's direction until the marching's distance to it
// meets its goal (a secant search, within max_step shortest edges of its
// original place and without flipping a face).
class FrontPlacement
{
public:
  FrontPlacement(const Placement& place,
    FastMarching& fm,
    std::vector<double>& cur,
    const std::vector<double>& target,
    const std::vector<double>& d0,
    const std::vector<double>& correction,
    const std::vector<char>& pinned,
    const GeodesicOptions& o,
    double range,
    std::size_t strips)
    : Place(place)
    , Fm(fm)
    , Cur(cur)
    , Target(target)
    , D0(d0)
    , Correction(correction)
    , Pinned(pinned)
    , O(o)
    , Tol(1e-3 * range / static_cast<double>(strips))
    , ShortTol(0.01 * range / static_cast<double>(strips))
  {
  }

  double operator()(const FastMarching::Front& f)
  {
    const auto vi = static_cast<std::size_t>(f.vertex);
    // The mark is an offset from the distance the front brings (the
    // vertex still at its original place): the moves upstream shorten the
    // marching's distances a little, more and more with the distance (on
    // armadillo up to 0.24 strip widths at the far end). Chasing the
    // original distances instead would spend the moves on that drift,
    // which the blind reading does not see (its strips come from the
    // result's own distances): twice the displacement, and strips left
    // unreached where the moves hit their bound.
    const double goal = f.distance + (Target[vi] - D0[vi]) + Correction[vi];
    // A reopened vertex stays where it is: the vertices accepted since
    // its move used that position.
    if (Pinned[vi] || f.revisit || std::isnan(goal) || std::fabs(goal - f.distance) <= Tol)
      return f.distance;
    // At most max_step shortest edges from its original place.
    const double x0[3] = { Cur[3 * vi], Cur[3 * vi + 1], Cur[3 * vi + 2] };
    const double bound = O.max_step * Place.min_edge[vi];
    double step = goal - f.distance, p[3], q[3], best[3] = { x0[0], x0[1], x0[2] };
    double bestErr = std::fabs(goal - f.distance), dBest = f.distance;
    double prevStep = 0, prevD = f.distance;
    for (int it = 0; it < O.max_iterations; ++it)
    {
      // Held at the bound twice in a row: the same point again, so the
      // remaining iterations would only repeat it.
      const double clamped = std::clamp(step, -bound, bound);
      if (clamped != step && it > 0 && clamped == prevStep)
        break;
      step = clamped;
      for (int k = 0; k < 3; ++k)
        q[k] = x0[k] + step * f.direction[static_cast<std::size_t>(k)];
      Place.Project(f.vertex, q, p);
      int halvings = 0;
      while ((Dist(p, x0) > bound || !Place.NoFlip(f.vertex, p, Cur)) && halvings < 8)
      {
        step *= 0.5;
        for (int k = 0; k < 3; ++k)
          q[k] = x0[k] + step * f.direction[static_cast<std::size_t>(k)];
        Place.Project(f.vertex, q, p);
        ++halvings;
      }
      if (halvings == 8)
        break;
      const double d = Fm.Evaluate(f.vertex, p, nullptr);
      const double err = goal - d;
      if (std::fabs(err) < bestErr)
      {
        bestErr = std::fabs(err);
        dBest = d;
        std::copy(p, p + 3, best);
      }
      // Done when on target, or when the bound or a flip cut the step:
      // the vertex is as far as it may go this pass.
      if (std::fabs(err) <= Tol || halvings > 0)
        break;
      // Secant step on the distance along the front (about one for one;
      // the projection onto the surface and the neighbours bend it).
      double slope = 1.0;
      if (it > 0 && step != prevStep)
        slope = std::clamp((d - prevD) / (step - prevStep), 0.2, 5.0);
      prevStep = step;
      prevD = d;
      step += err / slope;
    }
    std::copy(best, best + 3, Cur.begin() + static_cast<std::ptrdiff_t>(3 * vi));
    ShortOf += bestErr > ShortTol;
    return dBest;
  }

  /// The vertices left more than 1 % of a strip short of their goal.
  std::size_t ShortOf = 0;

private:
  const Placement& Place;
  FastMarching& Fm;
  std::vector<double>& Cur;
  const std::vector<double>& Target;
  const std::vector<double>& D0;
  const std::vector<double>& Correction;
  const std::vector<char>& Pinned;
  const GeodesicOptions& O;
  const double Tol, ShortTol;
};
} // namespace

GeodesicEmbedResult GeodesicEmbed(const TriMeshView& mesh,
  const std::vector<std::uint8_t>& bits,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& o,
  const SourceFinder& find_source)
{
  const std::size_t nstrips = bits.size();
  if (nstrips == 0 || assignment.size() != nstrips)
    throw std::invalid_argument("geodesic embedding: bits and strip assignment differ in size");
  if (!o.region.empty() && o.region.size() != mesh.num_vertices)
    throw std::invalid_argument("geodesic embedding: the region needs one flag per vertex");
  // ProMean's strip mean lies in [0, 1]: 1/2 +- alpha needs alpha < 1/2.
  // ProVar's second moment lies in [0, 1]: 1/3 +- alpha/3 allows alpha < 1.
  const double max_strength = MaxGeodesicStrength(o.statistic);
  if (!(o.strength > 0 && o.strength < max_strength))
    throw std::invalid_argument(
      "geodesic strength must lie in (0, " + std::to_string(max_strength) + ")");
  std::vector<int> wanted(nstrips);
  for (std::size_t i = 0; i < nstrips; ++i)
    wanted[assignment[i]] = bits[i] ? 1 : -1;

  const std::vector<double> original(mesh.xyz, mesh.xyz + 3 * mesh.num_vertices);
  // fm0: the original distances; fm: marching over the result (a copy of
  // the same set-up).
  FastMarching fm0(mesh, o.unfold_obtuse);
  FastMarching fm = fm0;
  std::unique_ptr<const Placement> placement;
  std::vector<double> boost(nstrips, 1.0);
  // Per-vertex correction of the goal: fast marching on the result (new
  // triangle shapes, a slightly different source) does not give back
  // exactly the distances the placement reached; each pass adds what it
  // measured, in the result's own strips, a fixed-point iteration.
  std::vector<double> correction(mesh.num_vertices, 0.0);
  GeodesicEmbedResult res;
  SurfacePoint source = find_source(original);
  std::vector<double> cur;
  std::size_t lastFailing = nstrips + 1;

  for (int pass = 0; pass < std::max(1, o.max_passes); ++pass)
  {
    // Targets from the original distances, the first beside the
    // placement's set-up. (Computing the next pass's beside the
    // verification march, before knowing it is needed, was slower on the
    // 2-core machine: 5.2 s against 3.5 s for the dragon's embedding.)
    std::vector<double> d0;
    // Outside the region (when there is one) a vertex lies in no strip.
    auto restricted = [&](std::vector<double> d)
    {
      if (!o.region.empty())
        for (std::size_t i = 0; i < d.size(); ++i)
          if (!o.region[i])
            d[i] = std::numeric_limits<double>::infinity();
      return d;
    };
    if (pass == 0)
      RunBoth(
        o.parallel,
        [&] { d0 = fm0.Distances(source); },
        [&] { placement = std::make_unique<const Placement>(mesh, fm0.Corners(), o); });
    else
      d0 = fm0.Distances(source);
    d0 = restricted(std::move(d0));
    const Placement& place = *placement;
    const GeodesicStrips s = BuildGeodesicStrips(d0, nstrips, o.trim, &mesh, o.equal_area);
    if (!(s.dmax > s.dmin))
      throw InputError("geodesic embedding: the distances from the source span no range");
    const auto members = StripMembers(s);
    if (pass == 0)
      res.vertices_unreachable = CheckReach(d0, s, nstrips);
    const std::vector<double> target = StripTargets(d0, s, members, wanted, boost, o);
    // Every pass places the vertices anew from the original surface.
    cur = original;
    std::vector<char> pinned(mesh.num_vertices, 0);
    if (s.vmin >= 0)
      pinned[static_cast<std::size_t>(s.vmin)] = 1;
    if (s.vmax >= 0)
      pinned[static_cast<std::size_t>(s.vmax)] = 1;
    for (int k = 0; k < 3; ++k)
      pinned[static_cast<std::size_t>(mesh.tri[3 * source.face + k])] = 1;

    // Placement, in front order.
    FrontPlacement visit(
      place, fm, cur, target, d0, correction, pinned, o, s.dmax - s.dmin, nstrips);
    fm.SetGeometry(cur.data());
    fm.March(source, cur.data(), std::ref(visit));
    // Blind verification on the result: its own source, marching, strips.
    const SurfacePoint found = find_source(cur);
    fm.SetGeometry(cur.data());
    const TriMeshView result{ cur.data(), mesh.num_vertices, mesh.tri, mesh.num_faces };
    const std::vector<double> dW = restricted(fm.Distances(found));
    const GeodesicStrips sW = BuildGeodesicStrips(dW, nstrips, o.trim, &result, o.equal_area);
    const auto soft = StripSoftValues(dW, sW, o);
    std::size_t failing = 0;
    for (std::size_t b = 0; b < nstrips; ++b)
      failing += wanted[b] * soft[b] < 0.5;
    const bool better = pass == 0 || failing <= res.strips_unreached;
    if (better)
    {
      res.xyz = cur;
      res.strip_of = sW.strip_of;
      res.distance = dW;
      res.strip_soft = soft;
      res.strips_unreached = failing;
      res.vertices_unreached = visit.ShortOf;
      res.source = found;
      res.dmin = sW.dmin;
      res.dmax = sW.dmax;
    }
    res.passes = pass + 1;
    // Done when every strip carries its bit, or when a pass no longer
    // helps (a strip whose vertices cannot move further).
    if (failing == 0 || (pass > 0 && failing >= lastFailing))
      break;
    lastFailing = failing;
    // Next pass: read from the source the result will be read from, and
    // push the strips that fell short harder.
    for (std::size_t b = 0; b < nstrips; ++b)
      if (wanted[b] * soft[b] < 0.5)
        boost[b] = std::min({ boost[b] * 1.5, 3.0, 0.9 * max_strength / o.strength });
    UpdateCorrection(target, dW, s, sW, o, correction);
    source = found;
  }
  return res;
}
} // namespace meshmark
