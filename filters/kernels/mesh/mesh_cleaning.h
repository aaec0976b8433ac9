// SPDX-License-Identifier: GPL-3.0-or-later
// Topology report and clean-up of polygon soups, on plain index arrays.
#pragma once

#include "mesh/mesh_types.h"

namespace meshmark
{
/// View of polygons: face f uses conn[offsets[f] .. offsets[f+1]).
struct PolygonView
{
  const double* xyz = nullptr;
  std::size_t num_vertices = 0;
  const Index* offsets = nullptr; // num_faces + 1 entries
  const Index* conn = nullptr;
  std::size_t num_faces = 0;
};

struct MeshReport
{
  std::size_t vertices = 0;
  std::size_t faces = 0;
  std::size_t non_triangles = 0;    // faces with other than 3 corners
  std::size_t degenerate_faces = 0; // a vertex index repeated within a face
  std::size_t duplicate_faces = 0;  // same vertex set as an earlier face
  std::size_t unreferenced_vertices = 0;
  std::size_t boundary_edges = 0;      // edges used by exactly one face
  std::size_t nonmanifold_edges = 0;   // edges used by three or more faces
  std::size_t components = 0;          // vertex-connected components of the faces
  std::size_t coincident_vertices = 0; // at the position of an earlier vertex (split seams)
  bool closed = false;                 // faces, no boundary and no non-manifold edge
};

/// The counts above for any polygon soup (faces of any size; offsets
/// ascending); coincident vertices only when xyz is given. An index of conn
/// out of range throws InputError.
MeshReport ComputeMeshReport(const PolygonView& mesh);

struct SanitizeOptions
{
  bool merge_points = false;   // merge coincident vertices
  double merge_tolerance = 0;  // absolute; 0 = exactly equal coordinates
  bool drop_duplicates = true; // drop faces with the vertex set of an earlier face
};

struct SanitizeResult
{
  std::vector<Index> tri;           // 3 per output face, in output vertex numbering
  std::vector<Index> vertex_source; // output vertex -> input vertex
  std::vector<Index>
    vertex_target; // input vertex -> output vertex (merged: its representative's), -1: dropped
  std::vector<Index> face_source; // output face -> input face (polygon)
  std::size_t degenerate_removed = 0;
  std::size_t duplicates_removed = 0;
  std::size_t unreferenced_removed = 0;
  std::size_t vertices_merged = 0;
  std::size_t polygons_triangulated = 0;
};

/// Per vertex, the first vertex (lowest index) with the same coordinates
/// (tolerance 0; -0 and +0 equal) or in the same cell of side `tolerance`:
/// itself when none comes before it. `merged` (optional) is increased by
/// the vertices that are not their own representative.
std::vector<Index> CoincidentRepresentatives(const double* xyz,
  std::size_t num_vertices,
  double tolerance = 0,
  std::size_t* merged = nullptr);

/// Split seams a change of the vertex positions opened: the vertices of
/// `before` at the position of an earlier one (`coincident`), those of them
/// that `after` put elsewhere than that first one (`opened`), and the widest
/// such gap (model units).
struct SeamGaps
{
  std::size_t coincident = 0;
  std::size_t opened = 0;
  double widest = 0;
};
SeamGaps MeasureSeamGaps(const double* before, const double* after, std::size_t num_vertices);

/// The surface of a mesh whose pieces meet at coincident vertices (split
/// seams): coincident vertices merged into one, triangles made degenerate
/// by that dropped (SanitizeMesh with merge_points, duplicates kept).
/// `target` (optional) receives each input vertex's vertex in the result
/// (-1 when no triangle uses it any more).
TriMesh WeldCoincident(const TriMeshView& mesh, std::vector<Index>* target = nullptr);

/// Triangulates polygons (fan from the first corner), optionally merges
/// coincident vertices, drops degenerate and duplicate faces and unreferenced
/// vertices. Throws InputError for NaN/Inf coordinates or indices out of range.
SanitizeResult SanitizeMesh(const PolygonView& mesh, const SanitizeOptions& options);
} // namespace meshmark
