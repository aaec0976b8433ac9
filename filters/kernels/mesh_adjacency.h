// SPDX-License-Identifier: GPL-3.0-or-later
// Vertex-to-vertex adjacency of a triangle mesh (unique undirected edges).
#pragma once

#include "mesh_types.h"

#include <vector>

namespace meshmark
{
/// Neighbours of vertex v: neighbours[start[v] .. start[v+1]), ascending.
struct VertexAdjacency
{
  std::vector<std::size_t> start;
  std::vector<Index> neighbours;
};

VertexAdjacency BuildVertexAdjacency(const TriMeshView& mesh);

/// Per face, the faces across its edges that exactly two faces share
/// (manifold edges), in ascending edge order.
std::vector<std::vector<Index>> BuildFaceNeighbours(const TriMeshView& mesh);
} // namespace meshmark
