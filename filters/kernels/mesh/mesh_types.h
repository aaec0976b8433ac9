// SPDX-License-Identifier: GPL-3.0-or-later
// Plain mesh containers shared by the kernels. No VTK here: a VTK filter maps
// its arrays onto these views (no copy) and calls a kernel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace meshmark
{
using Index = std::int64_t;

/// Read-only view of a triangle mesh: xyz holds 3*num_vertices doubles,
/// tri holds 3*num_faces vertex indices.
struct TriMeshView
{
  const double* xyz = nullptr;
  std::size_t num_vertices = 0;
  const Index* tri = nullptr;
  std::size_t num_faces = 0;
};

/// An owning triangle mesh (used by file formats and tests).
struct TriMesh
{
  std::vector<double> xyz;
  std::vector<Index> tri;
  std::size_t num_vertices() const { return xyz.size() / 3; }
  std::size_t num_faces() const { return tri.size() / 3; }
  TriMeshView view() const { return { xyz.data(), num_vertices(), tri.data(), num_faces() }; }
};

/// Polygons of any size: face f uses conn[offsets[f] .. offsets[f+1]).
struct PolygonMesh
{
  std::vector<double> xyz;
  std::vector<Index> offsets{ 0 };
  std::vector<Index> conn;
  std::size_t num_vertices() const { return xyz.size() / 3; }
  std::size_t num_faces() const { return offsets.size() - 1; }
};

/// Thrown by kernels for input that cannot be processed (bad file, bad mesh).
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};
} // namespace meshmark
