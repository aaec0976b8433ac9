// SPDX-License-Identifier: GPL-3.0-or-later
// Vertex-to-vertex adjacency of a triangle mesh (unique undirected edges).
#pragma once

#include "mesh_types.h"

namespace meshmark
{
/// Neighbours of vertex v: neighbours[start[v] .. start[v+1]), ascending.
struct VertexAdjacency
{
  std::vector<std::size_t> start;
  std::vector<Index> neighbours;
};

VertexAdjacency BuildVertexAdjacency(const TriMeshView& mesh);
} // namespace meshmark
