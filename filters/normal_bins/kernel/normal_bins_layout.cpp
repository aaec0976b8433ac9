// SPDX-License-Identifier: GPL-3.0-or-later
// The normal-bins layout: face normals, bin centres and frames, their
// centres of mass, which bins are eligible and which the key selects.
#include "normal_bins_detail.h"

#include "crypto/keyed_prf.h"
#include "geometry/mesh_geometry.h"
#include "mesh/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace meshmark
{
using namespace normal_bins_detail;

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

} // namespace meshmark
