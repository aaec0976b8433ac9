// SPDX-License-Identifier: GPL-3.0-or-later
// Closest point on a triangle mesh: a bounding-volume hierarchy of the
// triangles (median splits, built on one thread) and an exact point-triangle
// query. Between equally close triangles the lowest index wins, so results
// never depend on traversal or thread order.
#pragma once

#include "mesh/mesh_types.h"

#include <array>
#include <vector>

namespace meshmark
{
struct ClosestHit
{
  double distance = 0;
  Index face = -1;
  std::array<double, 3> point{};
  std::array<double, 3> weights{}; // barycentric weights of the face's corners
};

/// Exact closest point of triangle (a, b, c) to p, with barycentric weights.
void ClosestPointOnTriangle(const double* p,
  const double* a,
  const double* b,
  const double* c,
  double* closest,
  double* weights);

/// Where a line meets the mesh: the parameter t of origin + t dir, and the
/// face (-1: no face within the range asked).
struct LineHit
{
  double t = 0;
  Index face = -1;
};

/// Whether the line o + t w crosses triangle (a, b, c) (Moller-Trumbore:
/// o + t w = a + u (b - a) + v (c - a) with u, v >= -margin and u + v <=
/// 1 + margin), and its t; false when the line is parallel to the plane.
bool LineCrossesTriangle(const double* o,
  const double* w,
  const double* a,
  const double* b,
  const double* c,
  double& t,
  double margin = 0);

class TriangleBvh
{
public:
  /// The mesh must outlive the hierarchy.
  explicit TriangleBvh(const TriMeshView& mesh);

  /// The closest point of the mesh to p (the lowest face index among
  /// equally close ones). Faces likely to be close (hints, num_hints of
  /// them: e.g. those around the vertex being moved) are tried first, which
  /// bounds the search from the start; the result does not depend on them.
  /// faces_tried, if given, is increased by the number of faces tested
  /// (a degenerate mesh such as a fan makes every query test most faces).
  ClosestHit Closest(const double* p,
    const Index* hints = nullptr,
    std::size_t num_hints = 0,
    std::size_t* faces_tried = nullptr) const;

  /// The crossing of the line origin + t dir (|t| <= max_t) with the mesh
  /// of smallest |t| (between equal ones the lowest face index), or no
  /// face. dir need not be unit: t is in its units.
  LineHit NearestOnLine(const double* origin, const double* dir, double max_t) const;

private:
  struct Node
  {
    double lo[3], hi[3];
    Index first, count; // leaf: range in order_; inner: count = 0, first = right child
  };
  Index Build(Index begin, Index end, std::vector<std::array<double, 3>>& centroid);
  TriMeshView mesh_;
  std::vector<Node> nodes_;
  std::vector<Index> order_;
};
} // namespace meshmark
