// SPDX-License-Identifier: GPL-3.0-or-later
// Volume-moment alignment (Luo & Bors 2011, section III-A): exact moments of
// the solid up to order 3, from signed tetrahedra of each triangle with a
// reference point, integrated in closed form:
//   over a tetrahedron with corners 0, a, b, c and volume V,
//   integral of (w.x)^d = V d! 3! / (d + 3)! h_d(w.a, w.b, w.c),
// with h_d the complete homogeneous symmetric polynomial of degree d
// (d = 1: V/4 sum; d = 2: V/10 h_2; d = 3: V/20 h_3), and the second-order
// tensor as V/20 (a a^T + b b^T + c c^T + s s^T), s = a + b + c.
//
// The frame: centre = first moments / volume; principal axes = eigenvectors
// of the central second-order tensor by decreasing eigenvalue; e3 = e1 x e2;
// e1 and e2 flipped so that the third-order central moments along them
// (M300, M030 of the aligned solid) are positive (our reading of the paper's
// OCR-damaged rule). The normalised third moments (skewness) say how stable
// each sign is: near zero, a small attack may flip it.
//
// Open meshes enclose no volume. By default their holes are closed for the
// moment computation only: every directed edge without an opposite one gets
// a triangle to the mean of those edges' vertices (a cone over each hole).
// A few boundary edges, such as a simplification leaves, then change the
// frame by a negligible amount, where switching to other moments would give
// another frame. Surface moments (uniform area density, the same closed
// forms with d! 2! / (d + 2)!) are an option.
#pragma once

#include "mesh/mesh_types.h"

#include <array>
#include <utility>
#include <vector>

namespace meshmark
{
enum class MomentDomain
{
  Volume, // the solid; holes closed by cones for the moments only (default)
  Surface // the surface, uniform area density
};

struct MomentFrame
{
  double mass = 0; // volume (volume moments) or area (surface moments)
  std::array<double, 3> centre{};
  std::array<std::array<double, 3>, 3> axes{}; // rows e1, e2, e3: right-handed
  std::array<double, 3> eigenvalues{};         // central second moments along the axes
  std::array<double, 3> third{};               // central third moments along the axes
  std::array<double, 3> skewness{};            // third / (mass sigma^3), sigma^2 = eigenvalue/mass
  bool closed = true;                          // every directed edge has its opposite
  bool surface_moments = false;                // surface moments were asked for
  std::size_t closing_faces = 0;               // cone triangles added over holes
  bool inward = false;                         // faces were oriented inward (negative volume)

  /// World -> aligned: y = R (x - c), as a row-major 4x4 matrix.
  std::array<double, 16> Matrix() const;
  /// The frame with e1 and/or e2 negated (e3 follows): a sign hypothesis.
  MomentFrame WithSigns(bool flip1, bool flip2) const;
};

/// The axis the moments alone define when two principal moments (nearly)
/// coincide, so that the frame may turn freely about it (a surface of
/// revolution): 2 (e3) when e1 and e2 are alike, 0 (e1) when e2 and e3
/// are; -1 when all three differ by at least relative_gap, 3 when all three
/// are alike (no direction is defined). Alike: (larger - smaller) / larger
/// below relative_gap.
int SymmetryAxis(const MomentFrame& frame, double relative_gap = 0.05);

/// What the moments need from the topology: the directed edges without an
/// opposite (closed by cones), and whether a directed edge repeats.
struct MomentTopology
{
  std::vector<std::pair<Index, Index>> open_edges;
  bool duplicated = false;
};
/// From the triangles only (any mesh; the coordinates are not read).
MomentTopology AnalyseMomentTopology(const TriMeshView& mesh);

/// True when every directed edge has exactly one opposite directed edge.
bool IsClosedOriented(const TriMeshView& mesh);

/// topology: AnalyseMomentTopology(mesh), when the caller has it (the
/// coordinates may differ, the triangles not); computed otherwise.
MomentFrame ComputeMomentFrame(const TriMeshView& mesh,
  MomentDomain domain = MomentDomain::Volume,
  const MomentTopology* topology = nullptr);
} // namespace meshmark
