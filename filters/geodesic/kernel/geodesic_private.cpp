// SPDX-License-Identifier: GPL-3.0-or-later
#include "geodesic_private.h"

#include "geodesic_sync.h"
#include "geometry/triangle_bvh.h"
#include "geometry/volume_moments.h"
#include "records/owner_record.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace meshmark
{
namespace
{
constexpr const char* kFormat = "meshmark-geodesic-private-record";
constexpr int kVersion = 1;

constexpr const char* kMacPurpose = "geodesic-record-mac";

nlohmann::json Body(const GeodesicPrivateRecord& r)
{
  using nlohmann::json;
  json sources = json::array(), ranges = json::array();
  for (const auto& s : r.sources)
    sources.push_back(json::array({ s[0], s[1], s[2] }));
  for (const auto& g : r.ranges)
    ranges.push_back(json::array({ g[0], g[1] }));
  return { { "format", kFormat },
    { "version", kVersion },
    { "bits", r.bits },
    { "strength", r.strength },
    { "trim", r.trim },
    { "mesh", { { "vertices", r.vertices }, { "faces", r.faces } } },
    { "sources", sources },
    { "ranges", ranges },
    { "registration", RegistrationReferenceJson(r.reference) } };
}

std::array<double, 3> Triple(const nlohmann::json& v, const char* what)
{
  if (!v.is_array() || v.size() != 3)
    throw InputError(std::string("the record is damaged: ") + what + " is not three numbers");
  return { RecordFinite(v[0], what), RecordFinite(v[1], what), RecordFinite(v[2], what) };
}
} // namespace

std::string WriteGeodesicRecord(const GeodesicPrivateRecord& r, const std::string& key)
{
  return WriteSignedRecord(Body(r), key, kMacPurpose);
}

GeodesicPrivateRecord ReadGeodesicRecord(const std::string& text, const std::string& key)
{
  const nlohmann::json j =
    ReadSignedRecord(text, key, kFormat, kVersion, kMacPurpose, "a geodesic-private record");
  GeodesicPrivateRecord r;
  try
  {
    r.bits = RecordCount(j.at("bits"), "bits", 4096);
    r.strength = RecordFinite(j.at("strength"), "the strength");
    r.trim = RecordFinite(j.at("trim"), "the trim");
    r.vertices = RecordCount(j.at("mesh").at("vertices"), "the vertex count", 1ULL << 40);
    r.faces = RecordCount(j.at("mesh").at("faces"), "the face count", 1ULL << 40);
    const auto& s = j.at("sources");
    const auto& g = j.at("ranges");
    if (!s.is_array() || !g.is_array() || s.size() != g.size() || s.empty() ||
        s.size() > kPrivateGeodesicMaxRegions)
      throw InputError("the record's sources and ranges do not match");
    for (std::size_t k = 0; k < s.size(); ++k)
    {
      r.sources.push_back(Triple(s[k], "a source"));
      if (!g[k].is_array() || g[k].size() != 2)
        throw InputError("the record is damaged: a range is not two numbers");
      const double lo = RecordFinite(g[k][0], "a range"), hi = RecordFinite(g[k][1], "a range");
      if (!(lo >= 0 && hi > lo))
        throw InputError("the record holds impossible values: a strip range");
      r.ranges.push_back({ lo, hi });
    }
    r.reference = ParseRegistrationReference(j.at("registration"));
    CheckRegistrationReference(r.reference);
  }
  catch (const nlohmann::json::exception& e)
  {
    throw InputError(std::string("the record is incomplete: ") + e.what());
  }
  if (r.bits == 0 || !(r.strength > 0 && r.strength < kProVarMaxStrength) ||
      !(r.trim >= 0 && r.trim < 0.5) || !(r.reference.scale > 0) || !(r.reference.diagonal > 0) ||
      r.vertices == 0 || r.faces == 0)
    throw InputError("the record holds impossible values (bits, strength, trim, scale or size)");
  return r;
}

std::vector<SurfacePoint> PrivateGeodesicSources(const TriMeshView& m, std::size_t regions)
{
  if (regions == 0 || regions > kPrivateGeodesicMaxRegions)
    throw std::invalid_argument("geodesic-private: 1 to 16 regions");
  const MomentFrame f = ComputeMomentFrame(m);
  const auto& e1 = f.axes[0];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < m.num_vertices; ++i)
  {
    double t = 0;
    for (int k = 0; k < 3; ++k)
      t += (m.xyz[3 * i + k] - f.centre[static_cast<std::size_t>(k)]) *
           e1[static_cast<std::size_t>(k)];
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  const TriangleBvh bvh(m);
  std::vector<SurfacePoint> out;
  for (std::size_t r = 0; r < regions; ++r)
  {
    const double t =
      regions == 1 ? 0.0
                   : lo + (hi - lo) * (static_cast<double>(r) + 0.5) / static_cast<double>(regions);
    double q[3];
    for (int k = 0; k < 3; ++k)
      q[k] = f.centre[static_cast<std::size_t>(k)] + t * e1[static_cast<std::size_t>(k)];
    const ClosestHit h = bvh.Closest(q);
    if (h.face < 0)
      throw InputError("geodesic-private: the mesh has no faces");
    SurfacePoint s;
    s.face = h.face;
    s.point = h.point;
    out.push_back(s);
  }
  return out;
}

std::vector<int> NearestSourceRegions(const std::vector<std::vector<double>>& d)
{
  const std::size_t n = d.empty() ? 0 : d[0].size();
  std::vector<int> region(n, -1);
  for (std::size_t i = 0; i < n; ++i)
  {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < d.size(); ++k)
      if (d[k][i] < best)
      {
        best = d[k][i];
        region[i] = static_cast<int>(k);
      }
  }
  return region;
}

GeodesicPrivateEmbedResult GeodesicPrivateEmbed(const TriMeshView& mesh,
  const std::vector<std::uint8_t>& bits,
  const std::vector<std::size_t>& assignment,
  GeodesicOptions o,
  std::size_t regions)
{
  const std::vector<SurfacePoint> sources = PrivateGeodesicSources(mesh, regions);
  GeodesicPrivateEmbedResult res;
  {
    FastMarching fm(mesh, o.unfold_obtuse);
    std::vector<std::vector<double>> d;
    for (const auto& s : sources)
      d.push_back(fm.Distances(s));
    res.region_of = NearestSourceRegions(d);
  }
  // Each source as barycentric weights of its face: the placement pins the
  // source face's corners, so the point stays where it was.
  std::vector<std::array<double, 3>> weights;
  for (const auto& s : sources)
  {
    const Index* t = mesh.tri + 3 * s.face;
    double q[3], w[3];
    ClosestPointOnTriangle(
      s.point.data(), mesh.xyz + 3 * t[0], mesh.xyz + 3 * t[1], mesh.xyz + 3 * t[2], q, w);
    weights.push_back({ w[0], w[1], w[2] });
  }
  res.xyz.assign(mesh.xyz, mesh.xyz + 3 * mesh.num_vertices);
  res.strip_of.assign(mesh.num_vertices, -1);
  res.record.bits = assignment.size();
  res.record.strength = o.strength;
  res.record.trim = o.trim;
  res.record.vertices = mesh.num_vertices;
  res.record.faces = mesh.num_faces;
  o.equal_area = false; // the reading rebuilds equal-width strips from the range
  std::vector<double> soft_sum(assignment.size(), 0.0);
  for (std::size_t k = 0; k < sources.size(); ++k)
  {
    o.region.assign(mesh.num_vertices, 0);
    for (std::size_t i = 0; i < mesh.num_vertices; ++i)
      o.region[i] = res.region_of[i] == static_cast<int>(k);
    const Index face = sources[k].face;
    const std::array<double, 3> w = weights[k];
    auto fixed = [&, face, w](const std::vector<double>& xyz)
    {
      SurfacePoint s;
      s.face = face;
      const Index* t = mesh.tri + 3 * face;
      for (int c = 0; c < 3; ++c)
        s.point[static_cast<std::size_t>(c)] =
          w[0] * xyz[3 * t[0] + c] + w[1] * xyz[3 * t[1] + c] + w[2] * xyz[3 * t[2] + c];
      return s;
    };
    const TriMeshView now{ res.xyz.data(), mesh.num_vertices, mesh.tri, mesh.num_faces };
    GeodesicEmbedResult r = GeodesicEmbed(now, bits, assignment, o, fixed);
    res.xyz = std::move(r.xyz);
    res.strips_unreached += r.strips_unreached;
    // Region k's vertices stay where this pass put them: its soft values
    // on the result are final.
    for (std::size_t i = 0; i < assignment.size(); ++i)
      soft_sum[i] += r.strip_soft[assignment[i]];
    for (std::size_t i = 0; i < mesh.num_vertices; ++i)
      if (o.region[i])
        res.strip_of[i] = r.strip_of[i];
    const SurfacePoint s = fixed(res.xyz);
    res.record.sources.push_back(s.point);
    res.record.ranges.push_back({ r.dmin, r.dmax });
  }
  // The embedding's criterion for a strip (half the strength), on the mean.
  const double k = static_cast<double>(sources.size());
  for (std::size_t i = 0; i < assignment.size(); ++i)
    if ((bits[i] ? 1.0 : -1.0) * soft_sum[i] / k < 0.5)
      ++res.bits_unreached;
  return res;
}

namespace
{
// A region's strips between its recorded bounds, the copy's distances
// divided by lambda: noise, quantization or a coarser mesh lengthen the
// marching's distances by a few per cent, which moves the far strips by
// whole widths (bunny00 after noise 0.3 %: BER 0.54 at lambda = 1).
struct RegionRead
{
  std::vector<double> soft;      // per strip
  std::vector<std::size_t> size; // vertices per strip
  std::vector<int> strip_of;
  double score = 0;
};
struct Choice
{
  RegionRead read;
  double lambda = 1, dmin = 0, dmax = 0; // lambda 0: the region's own range
};

// lambda from 0.9 to 1.1 by 0.005, then by 0.001 around the best; a lambda
// must beat the best so far by kMinGain per bit (a weak mark, after
// remeshing, otherwise follows a chance peak: bunny00 remesh x1, BER 0.10
// at lambda = 1 against 0.49 chosen freely).
constexpr double kMinGain = 0.05;

// The regions of the record's sources found on the copy, each read.
class RegionReader
{
public:
  RegionReader(const TriMeshView& posed,
    const GeodesicPrivateRecord& rec,
    const GeodesicOptions& o,
    std::size_t strips)
    : Posed(posed)
    , Rec(rec)
    , O(o)
    , N(strips)
    , Nv(posed.num_vertices)
    , Bvh(posed)
    , Fm(posed, o.unfold_obtuse)
  {
  }

  // The recorded sources on the copy (those cropped away are not) and each
  // one's distances; returns how many were found.
  std::size_t FindSources(double max_offset)
  {
    for (std::size_t k = 0; k < Rec.sources.size(); ++k)
    {
      const ClosestHit h = Bvh.Closest(Rec.sources[k].data());
      if (h.face < 0 || !(h.distance <= max_offset))
        continue; // cropped away
      SurfacePoint s;
      s.face = h.face;
      s.point = h.point;
      D.push_back(Fm.Distances(s));
      Found.push_back(k);
      At.push_back(s);
    }
    if (!Found.empty())
      Nearest = NearestSourceRegions(D);
    return Found.size();
  }

  /// The record's index of the j-th source found.
  std::size_t Source(std::size_t j) const { return Found[j]; }

  RegionRead ReadRegion(std::size_t j, double lambda, double dmin, double dmax) const
  {
    GeodesicStrips s;
    s.num_strips = N;
    s.dmin = dmin;
    s.dmax = dmax;
    s.bounds.resize(N + 1);
    for (std::size_t b = 0; b <= N; ++b)
      s.bounds[b] = s.dmin + (s.dmax - s.dmin) * static_cast<double>(b) / static_cast<double>(N);
    s.strip_of.assign(Nv, -1);
    RegionRead rr;
    rr.size.assign(N, 0);
    std::vector<double> dk(Nv, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < Nv; ++i)
    {
      const double di = D[j][i] / lambda;
      if (Nearest[i] != static_cast<int>(j) || !(di > s.dmin && di < s.dmax))
        continue;
      const auto it = std::upper_bound(s.bounds.begin(), s.bounds.end(), di);
      const long b =
        std::clamp(static_cast<long>(it - s.bounds.begin()) - 1, 0L, static_cast<long>(N) - 1);
      s.strip_of[i] = static_cast<int>(b);
      dk[i] = di;
      ++rr.size[static_cast<std::size_t>(b)];
    }
    rr.soft = StripSoftValues(dk, s, O);
    for (std::size_t b = 0; b < N; ++b)
    {
      if (rr.size[b] < 4 || !std::isfinite(rr.soft[b]))
        rr.soft[b] = 0;
      rr.score += std::min(std::fabs(rr.soft[b]), 1.0); // magnitudes only: the null holds
    }
    rr.strip_of = std::move(s.strip_of);
    return rr;
  }

  // Region j's range: the recorded one scaled by the best lambda, or the
  // region's own.
  Choice ChooseRange(std::size_t j) const
  {
    const double gain = kMinGain * static_cast<double>(N);
    const std::size_t k = Found[j];
    Choice c;
    c.dmin = Rec.ranges[k][0];
    c.dmax = Rec.ranges[k][1];
    c.read = ReadRegion(j, 1.0, c.dmin, c.dmax);
    auto consider = [&](double lambda)
    {
      RegionRead rr = ReadRegion(j, lambda, Rec.ranges[k][0], Rec.ranges[k][1]);
      if (rr.score > c.read.score + gain)
      {
        c.read = std::move(rr);
        c.lambda = lambda;
      }
    };
    for (int t = -20; t <= 20; ++t)
      if (t != 0)
        consider(1.0 + 0.005 * t);
    const double centre = c.lambda;
    for (int t = -4; t <= 4; ++t)
      if (t != 0)
        consider(centre + 0.001 * t);
    // The region's own range too, as the blind reading takes it (area
    // quantiles of its distances, trimmed): when the region is whole, it
    // follows what smoothing or subdivision do to the distances better
    // than a scale of the recorded range (armadillo after 10 smoothing
    // iterations: BER 0.55 with the recorded range, 0.18 with its own).
    std::vector<double> dj(Nv, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < Nv; ++i)
      if (Nearest[i] == static_cast<int>(j))
        dj[i] = D[j][i];
    const GeodesicStrips own = BuildGeodesicStrips(dj, N, Rec.trim, &Posed, false);
    if (own.dmax > own.dmin)
    {
      RegionRead rr = ReadRegion(j, 1.0, own.dmin, own.dmax);
      if (rr.score > c.read.score + gain)
      {
        c.read = std::move(rr);
        c.lambda = 0;
        c.dmin = own.dmin;
        c.dmax = own.dmax;
      }
    }
    return c;
  }

  // The recorded source, projected onto a smoothed or subdivided copy, lies
  // off the embedded one by a fraction of a strip: the compass search of
  // geodesic_sync.h, reading this region with the range chosen, then the
  // range chosen again from where it ends. Returns the source's moves.
  std::size_t RefineSource(std::size_t j, Choice& c, const SourceSearchOptions& search)
  {
    const double lambda = c.lambda > 0 ? c.lambda : 1.0;
    const double dmin = c.dmin, dmax = c.dmax;
    auto read = [&](const SurfacePoint& sp)
    {
      D[j] = Fm.Distances(sp);
      Nearest = NearestSourceRegions(D);
      GeodesicExtractResult r;
      r.soft = ReadRegion(j, lambda, dmin, dmax).soft;
      r.strip_width = lambda * (dmax - dmin) / static_cast<double>(N);
      return r;
    };
    GeodesicExtractResult first;
    first.soft = c.read.soft;
    first.strip_width = lambda * (dmax - dmin) / static_cast<double>(N);
    auto score = [](const std::vector<double>& soft)
    {
      double sc = 0;
      for (double v : soft)
        sc += std::min(std::fabs(v), 1.0);
      return sc;
    };
    const RefinedReading r =
      meshmark::RefineSource(Posed, Bvh, At[j], std::move(first), read, score, search);
    At[j] = r.source;
    D[j] = Fm.Distances(At[j]);
    Nearest = NearestSourceRegions(D);
    c = ChooseRange(j);
    return r.moves;
  }

private:
  const TriMeshView& Posed;
  const GeodesicPrivateRecord& Rec;
  const GeodesicOptions& O;
  const std::size_t N, Nv; // strips, vertices
  const TriangleBvh Bvh;
  FastMarching Fm;
  std::vector<std::vector<double>> D; // per source found: the distances
  std::vector<std::size_t> Found;     // the record's index of each
  std::vector<SurfacePoint> At;       // the sources on the copy
  std::vector<int> Nearest;           // per vertex: the region it is in
};
} // namespace

GeodesicPrivateReading GeodesicPrivateRead(const TriMeshView& posed,
  const GeodesicPrivateRecord& rec,
  const std::vector<std::size_t>& assignment,
  const GeodesicOptions& o,
  double max_offset,
  const SourceSearchOptions& search)
{
  const std::size_t n = assignment.size(), nv = posed.num_vertices;
  GeodesicPrivateReading out;
  out.soft.assign(n, 0.0);
  out.region_of.assign(nv, -1);
  out.strip_of.assign(nv, -1);
  RegionReader reader(posed, rec, o, n);
  out.regions_read = reader.FindSources(max_offset);
  if (out.regions_read == 0)
    return out;
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (std::size_t j = 0; j < out.regions_read; ++j)
  {
    const std::size_t k = reader.Source(j);
    Choice c = reader.ChooseRange(j);
    if (search.max_reads > 0)
      out.source_moves += reader.RefineSource(j, c, search);
    const RegionRead& best = c.read;
    out.lambda.push_back(c.lambda);
    for (std::size_t i = 0; i < nv; ++i)
      if (best.strip_of[i] >= 0)
      {
        out.region_of[i] = static_cast<int>(k);
        out.strip_of[i] = best.strip_of[i];
      }
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::size_t b = assignment[i];
      if (best.size[b] >= 4)
      {
        sum[i] += best.soft[b];
        ++count[i];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    out.soft[i] = count[i] ? sum[i] / count[i] : 0.0;
  return out;
}
} // namespace meshmark
