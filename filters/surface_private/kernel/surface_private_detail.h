// SPDX-License-Identifier: GPL-3.0-or-later
// What the surface-private kernel's files share (not installed): the
// patches' limits and geometry (surface_private_patches.cpp) and the bits
// of a record's patches (surface_private_record.cpp).
#pragma once

#include "surface_private.h"

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

namespace meshmark::surface_detail
{
inline constexpr std::size_t kMaxPatches = 65536;
inline constexpr std::size_t kBlock = 4096; // vertices per block of the parallel loops
inline constexpr std::size_t kMinPatchVertices = 32;
// The joint fit of layered patches solves for the patches of every layer
// but the first at once (a dense system): at most this many.
inline constexpr std::size_t kMaxSharedUnknowns = 4096;
// Candidates the spread assignment weighs per choice (in key order).
inline constexpr std::size_t kSpreadCandidates = 1024;

/// Farthest-point sampling of `count` vertices from `start` (threads do not
/// change the result).
std::vector<std::array<double, 3>> FarthestPoints(const TriMeshView& m,
  std::size_t start,
  std::size_t count,
  const ParallelFor& parallel);
/// The centres of a layer: [first, last).
std::pair<std::size_t, std::size_t> LayerRange(const SurfacePatches& p, std::size_t layer);
/// Nearest centre of x in a layer (lowest index among equally near ones; -1
/// with no centre) and its squared distance.
std::pair<int, double> NearestCentre(const SurfacePatches& p, const double* x, std::size_t layer);
/// Nearest centre of x in a layer and the distance h to the nearest
/// bisector plane with another centre of the layer.
std::pair<int, double> NearestAndBisector(const SurfacePatches& p,
  const double* x,
  std::size_t layer);
/// The smooth step of a patch's weight.
double Smooth(double u);
/// The bit and sign of each of a record's patches (as its version assigns them).
PatchBits RecordPatchBits(const SurfacePrivateRecord& rec, const std::string& key);
} // namespace meshmark::surface_detail
