// SPDX-License-Identifier: GPL-3.0-or-later
// Fast marching on triangle meshes (Kimmel & Sethian, PNAS 1998): geodesic
// distances from a source point inside a triangle.
//
// A Dijkstra-like front with a binary heap accepts vertices in order of
// distance, O(N log N). A vertex C of a triangle (A, B, C) with A and B
// accepted gets the planar wavefront solution: the virtual point source S in
// the triangle's plane with |SA| = dA and |SB| = dB, on the far side of AB,
// gives dC = |SC| when the ray S -> C crosses the edge AB; otherwise (and
// always as a candidate) dC = dA + |AC| or dB + |BC|.
//
// Obtuse angles at C break the monotone update. Following Kimmel & Sethian,
// such an angle is split at set-up: the triangles across AB are unfolded
// into the plane of (A, B, C), one after another, until a vertex D falls
// inside the section where the angles ACD and DCB are both acute; C is then
// updated from the virtual triangles (A, D, C) and (D, B, C). The chain of
// unfolded triangles is found at set-up; D's place is unfolded again from
// the current coordinates at each update, so that a vertex moved while the
// front advances (the watermark's placement) gets the value that marching
// over the final mesh gives.
#pragma once

#include "mesh/mesh_topology.h"
#include "mesh/mesh_types.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace meshmark
{
/// A point on the surface: inside (or on) triangle `face`.
struct SurfacePoint
{
  Index face = -1;
  std::array<double, 3> point{};
};

/// The centroid of face `face` (of the triangles tri, over the interleaved
/// coordinates xyz) as a surface point: a fixed source for tests and
/// callers that choose the face themselves.
SurfacePoint FaceCentroid(const double* xyz, const Index* tri, Index face);

class FastMarching
{
public:
  /// Topology and the obtuse-angle splits come from `mesh` (its geometry at
  /// this moment); the mesh's index arrays must outlive the object.
  /// split_obtuse = false: every angle takes the direct update (with the
  /// crossing check and the edge updates), no unfolding.
  explicit FastMarching(const TriMeshView& mesh, bool split_obtuse = true);

  /// The mesh's vertex-to-corner table (shared by copies of this object;
  /// others may use it rather than build their own).
  const VertexCorners& Corners() const { return topo_->corners; }

  /// New coordinates, same triangles: the obtuse splits are recomputed
  /// (the topology is kept). The array must outlive its use.
  void SetGeometry(const double* xyz);

  /// Geodesic distance of every vertex from the source (inf where the
  /// front cannot reach: another connected component), over the
  /// coordinates of the last SetGeometry (initially the mesh's).
  std::vector<double> Distances(const SurfacePoint& source);

  /// What the front knows when it accepts a vertex.
  struct Front
  {
    Index vertex;
    double distance;                 // tentative distance from accepted vertices
    std::array<double, 3> direction; // unit propagation direction at the vertex
    bool revisit;                    // accepted before, reopened by a shorter path
  };
  /// Called as each vertex is accepted; may move that vertex (in the memory
  /// behind `xyz` given to March) and returns the distance it keeps.
  using Visitor = std::function<double(const Front&)>;

  /// Marching over the coordinates `xyz` (read as the front advances, so a
  /// visitor may change the accepted vertex).
  std::vector<double> March(const SurfacePoint& source, const double* xyz, const Visitor& visit);

  /// During March (from a visitor): the distance vertex v would have at
  /// position p, from its already accepted neighbours; direction receives
  /// the propagation direction there (may be null).
  double Evaluate(Index v, const double* p, double* direction) const;

  /// Number of obtuse angles split by unfolding, and those left unsplit
  /// (boundary reached or no vertex in the section within the search).
  std::size_t NumSplits() const { return split_vertex_.size(); }
  std::size_t NumUnsplit() const { return unsplit_; }

private:
  template<bool WithDirection, class Relevant, class Fresh>
  double EvaluateFaces(Index v,
    const double* pos,
    double* direction,
    Relevant relevant,
    Fresh fresh) const;

  TriMeshView mesh_;
  const double* xyz_ = nullptr;          // coordinates of the current march
  const double* xyz_geometry_ = nullptr; // coordinates the splits were made for
  // The mesh's connectivity, shared by copies (one set-up for several
  // marchings over the same triangles).
  struct Topology
  {
    std::vector<Index> face_adj; // face across each face edge (BuildFaceAcross)
    VertexCorners corners;       // per vertex its corners (3 face + k)
  };
  std::shared_ptr<const Topology> topo_;
  bool split_obtuse_ = true;
  std::vector<int> split_of_corner_; // per face corner: split index or -1
  std::vector<Index> split_vertex_;  // D
  // Per split: the vertices unfolded across AB one after another (CSR),
  // and for each whether it replaced the A-side (0) or B-side (1) end of
  // the edge crossed next, or is D (2).
  std::vector<Index> chain_start_, chain_vertex_;
  std::vector<char> chain_side_;
  std::vector<Index> dep_start_, dep_corner_; // per D: corners it supports
  std::size_t unsplit_ = 0;
  std::vector<double> dist_;
  std::vector<char> accepted_;
  // Work arrays of March, kept between runs.
  std::vector<std::array<double, 3>> dir_;
  std::vector<Index> stamp_;
  std::vector<std::pair<double, Index>> heap_storage_;
  std::vector<unsigned char> reopened_;
  std::vector<Index> changed_, evaluated_;
};
} // namespace meshmark
