// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark reordering attack: random permutations of vertex and face order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace meshmark
{
struct Reordering
{
  std::vector<std::size_t> vertex_order; // new vertex i = old vertex_order[i]
  std::vector<std::size_t> face_order;   // new face j = old face_order[j]
};

/// Two uniformly random permutations, deterministic for a seed: of
/// num_vertices vertices and num_faces faces (either may be 0). Output:
/// vertex_order of size num_vertices, face_order of size num_faces.
Reordering DrawReordering(std::uint64_t seed, std::size_t num_vertices, std::size_t num_faces);
} // namespace meshmark
