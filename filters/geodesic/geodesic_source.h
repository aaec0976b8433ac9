// SPDX-License-Identifier: GPL-3.0-or-later
// The key-driven source of the geodesic method (Luo & Bors 2011, III-A):
// a direction drawn from the key in the moment frame; the whole line
// through the centre along it (s = c + t r, t in R) meets the surface; the
// intersection farthest from the centre is the source. When the line
// misses, the next direction is drawn. Every triangle is intersected
// exactly with the line, and ties go to the lowest triangle index.
// Private to the module.
#pragma once

#include "geometry/fast_marching.h"
#include "geometry/volume_moments.h"
#include "mesh/mesh_types.h"

#include <array>
#include <string>

namespace meshmark
{
struct SourceSearch
{
  SurfacePoint source;
  std::array<double, 3> direction{}; // world direction of the line used
  double t = 0;                      // source = centre + t direction
  int attempts = 0;                  // directions drawn
};

/// What a filter warns when the frame has a symmetry axis (SymmetryAxis;
/// empty if it has none).
std::string SymmetryWarning(const MomentFrame& frame);

/// When two principal moments coincide (SymmetryAxis 0 or 2: a surface of
/// revolution), the frame's turn about the remaining axis is undefined and
/// a key direction in it would move with any small change of the mesh; the
/// line is then that axis itself (sign-free, as the farthest intersection
/// is), and the key drives only the strips' bits.
/// Throws InputError when no direction of max_attempts meets the surface.
SourceSearch FindGeodesicSource(const TriMeshView& mesh,
  const MomentFrame& frame,
  const std::string& key,
  int max_attempts = 64);
} // namespace meshmark
