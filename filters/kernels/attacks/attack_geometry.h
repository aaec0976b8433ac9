// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark attacks whose definition MeshMark implements itself because
// the protocol's rule differs from what a library does (see
// docs in docs/benchmark.md): Laplacian smoothing, quantization and plane cropping.
#pragma once

#include "mesh/mesh_types.h"

#include <cstdint>

namespace meshmark
{
/// Benchmark Laplacian smoothing: uniform 1/degree weights,
/// p += lambda (mean of the edge neighbours - p), all vertices updated at
/// once per iteration. Isolated vertices stay. In place.
void LaplacianSmooth(double* xyz, const TriMeshView& mesh, double lambda, int iterations);

/// Per axis the bounding box is split into 2^bits cells and each coordinate
/// is rounded to the nearest grid node (2^bits + 1 nodes per axis). In place.
void Quantize(double* xyz, std::size_t n, int bits);

/// Removes the part of the mesh beyond a plane whose normal is drawn from the
/// seed, the plane placed so that `percent` % of the vertices go; faces that
/// use a removed vertex go too, and so do vertices no face uses any more.
TriMesh CropByPlane(const TriMeshView& mesh, double percent, std::uint64_t seed);
} // namespace meshmark
