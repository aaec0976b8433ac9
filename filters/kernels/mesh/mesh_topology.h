// SPDX-License-Identifier: GPL-3.0-or-later
// The topology of a triangle mesh, built in one place for every kernel:
// vertex-to-corner (and so vertex-to-face) tables, vertex adjacency, the
// face across each face edge, and the mean edge length. All are linear in
// the faces but for a sort of each vertex's own few entries, and give the
// same order whatever the machine. A triangle's corner k of face f is
// numbered 3 f + k; its face edge e joins corners e and (e + 1) % 3.
// Precondition of every builder: 0 <= tri[i] < num_vertices.
#pragma once

#include "mesh/mesh_types.h"

#include <cstdint>
#include <vector>

namespace meshmark
{
/// Per vertex v, its corners corner[start[v] .. start[v + 1]) in face
/// order: for each face f holding v, one entry per occurrence of v, each
/// 3 f + k with k the *first* corner of f at v (a face repeating a vertex
/// lists it twice, with the same corner). start has num_vertices + 1
/// entries, corner 3 num_faces; corner / 3 is the face.
struct VertexCorners
{
  std::vector<Index> start, corner;
  Index Begin(std::size_t v) const { return start[v]; }
  Index End(std::size_t v) const { return start[v + 1]; }
  /// Face of the j-th entry (Begin(v) <= j < End(v)).
  Index FaceAt(Index j) const { return corner[static_cast<std::size_t>(j)] / 3; }
};
VertexCorners BuildVertexCorners(const TriMeshView& mesh);

/// Neighbours of vertex v: neighbours[start[v] .. start[v+1]), ascending,
/// each once (the unique undirected edges).
struct VertexAdjacency
{
  std::vector<std::size_t> start;
  std::vector<Index> neighbours;
};
VertexAdjacency BuildVertexAdjacency(const TriMeshView& mesh);

/// Per face edge 3 f + e (3 num_faces entries): the face across it when
/// exactly two face edges of two different faces share that undirected
/// edge (a manifold interior edge), else -1 (a boundary, a non-manifold
/// edge, or a face meeting itself).
std::vector<Index> BuildFaceAcross(const TriMeshView& mesh);

/// Per face, the faces across its manifold edges (BuildFaceAcross), in
/// ascending order of the edge key min(a, b) * num_vertices + max(a, b):
/// face f's are face[3 f] .. face[3 f + Count(f)), the rest of its three
/// entries -1 (flat: no allocation per face).
struct FaceNeighbours
{
  std::vector<Index> face;
  std::size_t Count(std::size_t f) const
  {
    std::size_t k = 0;
    while (k < 3 && face[3 * f + k] >= 0)
      ++k;
    return k;
  }
  const Index* Begin(std::size_t f) const { return face.data() + 3 * f; }
  const Index* End(std::size_t f) const { return Begin(f) + Count(f); }
};
FaceNeighbours BuildFaceNeighbours(const TriMeshView& mesh);

/// Mean length of the 3 num_faces face edges (an interior edge counts
/// twice, a boundary edge once); 0 without faces.
double MeanEdgeLength(const TriMeshView& mesh);
} // namespace meshmark
