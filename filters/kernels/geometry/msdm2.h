// SPDX-License-Identifier: GPL-3.0-or-later
// MSDM2 (Lavoue, Computer Graphics Forum 2011), implemented from the paper's
// structure as summarised in the benchmark protocol:
// 1. curvature at scale r: (|kmin| + |kmax|)/2 from the normal-cycle tensor
//    of Cohen-Steiner & Morvan over the ball of radius r (edges clipped at
//    the ball, the ball's surface area taken as pi r^2), times the largest
//    bounding-box dimension of the reference;
// 2. matching: the reference curvature at each distorted vertex's closest
//    point on the reference (barycentric interpolation, supplied by caller);
// 3. local statistics over the vertices within h = 5r (connected to the
//    centre through vertices within h), Gaussian weights of sigma h/2;
// 4. local distortion (L + C + S/2)/2.5 with stabilising constant c;
// 5. scales r = 0.002, 0.003, 0.004 x largest dimension, averaged per
//    vertex; Minkowski mean of exponent 3; both directions averaged.
#pragma once

#include "mesh/mesh_types.h"

namespace meshmark
{
/// Per-vertex (|kmin| + |kmax|)/2 at scale `radius` (model units^-1).
std::vector<double> CurvatureAtScale(const TriMeshView& mesh, double radius);

/// Where each vertex of the distorted mesh lands on the reference: a face
/// of the reference and barycentric weights of its three corners.
struct SurfaceMatch
{
  std::vector<Index> face;
  std::vector<double> weights; // 3 per vertex
};

/// Per-vertex local distortion of `distorted` against the reference, for one
/// scale: curvatures of both meshes given, the reference's interpolated at
/// the matches.
std::vector<double> LocalDistortion(const TriMeshView& distorted,
  const std::vector<double>& curv_distorted,
  const std::vector<double>& curv_reference_matched,
  double h,
  double c);

struct Msdm2Options
{
  double scales[3] = { 0.002, 0.003, 0.004 }; // x largest bounding-box dimension
  double c = 1.0;                             // stabilising constant
};

/// One direction: the distorted mesh against the reference.
/// `largest_dimension` is the reference's largest bounding-box side.
/// local (optional) receives the per-vertex value averaged over scales.
double Msdm2OneWay(const TriMeshView& reference,
  const TriMeshView& distorted,
  const SurfaceMatch& match,
  double largest_dimension,
  const Msdm2Options& options,
  std::vector<double>* local = nullptr);
} // namespace meshmark
