// SPDX-License-Identifier: GPL-3.0-or-later
// Synthetic mesh edits shared by the kernel and filter tests (no VTK).
#pragma once

#include "mesh/mesh_types.h"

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

} // namespace meshmark_test
