// SPDX-License-Identifier: GPL-3.0-or-later
// Synthetic mesh edits shared by the kernel and filter tests (no VTK).
#pragma once

#include "mesh/mesh_types.h"

#include <cstdint>
#include <vector>

namespace meshmark_test
{
/// The mesh in two pieces that meet at a split seam, as meshes with texture
/// seams come: the faces whose centroid lies at x >= 0 get copies of their
/// vertices (appended after the originals, in index order) wherever those
/// are shared with a face at x < 0. `copies` (optional) receives, per copy,
/// the vertex it copies.
meshmark::TriMesh SplitAtSeam(const meshmark::TriMesh& mesh,
  std::vector<meshmark::Index>* copies = nullptr);

/// A closed, outward-oriented, bumpy ellipsoid: the unit icosphere of
/// `levels` subdivisions (meshmark::UnitIcosphere) pushed onto
/// x^2 + (y/0.8)^2 + (z/0.6)^2 = 1 with a low-frequency bump, so that its
/// normals and geodesics vary. 10 * 4^levels + 2 vertices.
meshmark::TriMesh BumpyEllipsoid(int levels);

/// n pseudo-random bits from a seed (std::mt19937).
std::vector<std::uint8_t> KeyBits(std::size_t n, unsigned seed);
} // namespace meshmark_test
