// SPDX-License-Identifier: GPL-3.0-or-later
// Bins of face normals (Benedens 1999, step E2): bin centres on the unit
// sphere, a radius per bin with non-overlap enforced, the bin of every face
// normal, and the 2D bin map in the paper's units (angle from the centre
// divided by the bin radius, so that the border is the unit circle).
#pragma once

#include "mesh/mesh_types.h"
#include "mesh/parallel_for.h"
#include "mesh/vec3.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace meshmark
{
using Direction = Vec3;

/// Angle between two unit directions (radians).
double AngleBetween(const Direction& a, const Direction& b);

/// An icosahedron subdivided `level` times (each triangle into four),
/// vertices projected onto the unit sphere: 10 * 4^level + 2 vertices.
TriMesh UnitIcosphere(int level);
/// Its vertices as bin centres: 12, 42, 162, 642 ...
std::vector<Direction> IcosahedronCentres(int level);
/// n points spread evenly over the sphere (golden-angle spiral), any n >= 1.
std::vector<Direction> SpreadCentres(std::size_t n);
/// n directions drawn from the key (uniform on the sphere).
std::vector<Direction> KeyCentres(const std::string& key, std::size_t n);

/// The candidate centres of a layout (0 icosahedron of `level`
/// subdivisions, 1 n spread points, 2 n points drawn from the key, which
/// must not be empty) — the filters' Centres property.
std::vector<Direction> BinCentresFor(int layout, int level, std::size_t n, const std::string& key);

/// Per bin: the requested radius (radians), capped at half the angle to
/// the nearest other centre, so that no two bins overlap.
std::vector<double> BinRadii(const std::vector<Direction>& centres, double requested);

/// Bin of each direction (unit vectors, xyz interleaved): the centre whose
/// cone of its radius holds it, -1 for none. Each direction on its own:
/// the same result with any ParallelFor.
std::vector<int> AssignToBins(const std::vector<double>& directions,
  const std::vector<Direction>& centres,
  const std::vector<double>& radii,
  const ParallelFor& parallel = SequentialFor);

/// An orthonormal frame (u, v) of the plane orthogonal to the centre: the
/// 2D map of a bin is expressed in it.
struct BinFrame
{
  Direction u, v;
};
/// Precondition: a unit centre. Deterministic: u is the axis least aligned
/// with the centre, projected and normalised; v = centre x u.
BinFrame MakeBinFrame(const Direction& centre);

/// 2D map of direction n in the bin of `centre` and `radius`: angle to the
/// centre over the radius, along the tangent direction of n. The
/// normal-bin search computes the same arithmetic two faces at a time
/// (Cost in normal_bins_search.cpp): a change here belongs there too,
/// and the pinned outputs (tests/pinned_outputs.txt) show a difference.
inline std::array<double, 2> BinMap2D(const Direction& n,
  const Direction& c,
  const BinFrame& f,
  double radius)
{
  const double x = Dot(n, f.u), y = Dot(n, f.v);
  const double t =
    std::sqrt(x * x + y * y); // not hypot: the embedding calls this millions of times
  const double angle = std::atan2(t, Dot(n, c));
  if (!(t > 0))
    return { 0, 0 };
  const double s = angle / radius / t;
  return { x * s, y * s };
}

} // namespace meshmark
