// SPDX-License-Identifier: GPL-3.0-or-later
// Consistent face orientation (Benedens 1999, step E1).
//
// By connectivity (the default): faces are visited breadth-first across
// edges shared by exactly two faces, each neighbour turned so that the
// shared edge runs the opposite way in it; then each connected piece is
// turned as a whole so that its signed volume (about its vertex mean) is
// positive: outward on closed pieces.
//
// The paper's rule: each face on its own, its normal pointing away from the
// vertex centre of mass (the text's "greater angle" would point it inward;
// read as the outward choice for convex objects). On non-convex meshes it
// disagrees with the outward normal on many faces, and a face nearly
// tangent to the ray from the centre flips under small attacks.
#pragma once

#include "mesh/mesh_types.h"

#include <vector>

namespace meshmark
{
struct OrientationResult
{
  std::vector<Index> tri;       // the triangles, reoriented
  std::size_t flipped = 0;      // faces whose corner order was reversed
  std::size_t components = 0;   // connected pieces (connectivity rule)
  std::size_t near_tangent = 0; // centre rule: faces within 5 degrees of tangent to the ray
};

/// The two rules above. Input: any triangle mesh (valid indices;
/// non-manifold edges are not crossed). Output: tri with 3 * num_faces
/// indices, each face its input corners or their reverse.
OrientationResult OrientByConnectivity(const TriMeshView& mesh);
OrientationResult OrientFromCentre(const TriMeshView& mesh);

/// True when faces a and b of two meshes with the same vertices have the
/// same corner cycle (the same orientation).
bool SameOrientation(const Index* a, const Index* b);
} // namespace meshmark
