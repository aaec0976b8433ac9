// SPDX-License-Identifier: GPL-3.0-or-later
// The deployment attacks: what a copy goes through when it is published on
// the web. Draco compression (encode, then decode) and meshoptimizer's
// simplifier (the library behind gltfpack).
#pragma once

#include "mesh/mesh_types.h"

namespace meshmark
{
/// The bounds of Draco's position quantization this attack accepts (its
/// default is 11 bits).
constexpr int kMinDracoBits = 8;
constexpr int kMaxDracoBits = 14;

/// The mesh encoded by Draco with its positions quantized to `bits` bits
/// and decoded again, with the options of `draco_encoder -qp bits` (its
/// default compression level, 7) and of `draco_decoder`: the vertices and
/// faces in Draco's order. Throws std::invalid_argument for bits out of
/// [kMinDracoBits, kMaxDracoBits], std::runtime_error when Draco fails.
TriMesh DracoRoundTrip(const TriMesh& mesh, int bits);

/// meshoptimizer's simplifier keeping about `keep_percent` % of the
/// triangles (in (0, 100]), with no error bound (the level sets the
/// triangle count, as the benchmark's simplification does), then the
/// vertices no face uses dropped (the others in their order). Throws
/// std::invalid_argument for a percentage out of range.
TriMesh MeshoptSimplify(const TriMesh& mesh, double keep_percent);
} // namespace meshmark
