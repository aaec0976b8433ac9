// SPDX-License-Identifier: GPL-3.0-or-later
// surface-private: the mark as smooth bumps of the surface along its
// normals, read against the owner's samples of the original surface (after
// E. Praun, H. Hoppe, A. Finkelstein, Robust mesh watermarking, SIGGRAPH
// 1999: a private mark in low-frequency displacements of the surface,
// read by comparing the registered suspect with the original).
//
// Patches: P = R N centres by farthest-point sampling of the vertices
// (Euclidean, from a key-chosen vertex), each vertex in the patch of its
// nearest centre. A mesh too small for R N patches of 32 vertices or more
// gets R layers of N patches instead: the farthest-point sampling goes on
// for R N centres and layer l is its l-th run of N, so a layer's centres
// sit in the gaps of the layers before it; each layer is a partition of
// its own, and every vertex carries one bump per layer, each 1 / sqrt(R)
// of the strength. Every bit owns R patches, spread: a key order of the
// bits, each bit's next patch the free one farthest from its others, then
// swaps that part the closest pair of the worst-spread bit while the
// minimum grows, so that a crop rarely takes all of a bit's patches
// (record version 1: a plain key permutation, one layer). Every patch has
// a key sign sigma. A vertex's weight rises smoothly from 0 on its
// patch's border to 1 at its deepest point: w = s(h / depth), s(u) = u^2
// (3 - 2 u), h the distance to the nearest bisector plane with another
// centre, depth the largest h of the patch. The embedding moves each
// vertex along its unit normal by a sigma b w, a the strength (% of the
// bounding-box diagonal) and b = +-1 the bit. Because the bumps belong to
// the surface, not to its vertices, they survive remeshing, simplification
// and subdivision; a crop removes some of a bit's patches, not all.
//
// The record keeps the centres and depths, the registration reference and
// samples of the original: up to `samples` vertices per patch, with their
// unit normals. The reading registers the suspect (registration.h), meets
// the line through each sample along its normal with the suspect's
// surface (the crossing of smallest |t| within max_offset), fits d = c +
// beta w per patch (least squares: the constant takes up what smoothing or
// simplification shift the patch by), and averages sigma beta / a over a
// bit's patches, weighted by their information over residual variance. A
// bit without a patch read (cropped away) reads 0. With layers, the fit is
// joint: each first-layer patch has its own constant and templates, the
// other layers' betas are shared unknowns (eliminated patch by patch).
#pragma once

#include "geometry/registration.h"
#include "mesh/mesh_types.h"
#include "mesh/parallel_for.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace meshmark
{
constexpr double kSurfacePrivateDefaultStrength = 0.05; // % of the diagonal
constexpr double kSurfacePrivateMaxStrength = 5.0;
constexpr double kSurfacePrivateCalibrationCeiling = 1.0;

constexpr int kSmoothingTemplates[] = { 10, 50 };

struct SurfacePrivateOptions
{
  double strength = kSurfacePrivateDefaultStrength; // peak height, % of the diagonal
  std::size_t replicas = 3;  // patches per bit (as layers where a patch would have < 32 vertices)
  std::size_t samples = 256; // samples kept per patch (at most)
  ParallelFor parallel = SequentialFor;
};

/// The patches: centres (farthest-point sampling from a key-chosen vertex)
/// and each patch's depth, in `layers` equal runs (layer l: centres l P/L
/// to (l + 1) P/L - 1).
struct SurfacePatches
{
  std::vector<std::array<double, 3>> centres;
  std::vector<double> depth;
  std::size_t layers = 1;
};

/// Patch and weight of a point in a layer: the nearest centre of the layer
/// (the lowest index among equally near ones) and s(h / depth) (0 with one
/// patch or no depth).
struct PatchWeight
{
  int patch = -1;
  double weight = 0;
};
PatchWeight WeightAt(const SurfacePatches& p, const double* x, std::size_t layer = 0);

/// Bit and sign of every patch.
struct PatchBits
{
  std::vector<std::size_t> bit;
  std::vector<double> sign;
};
/// Record version 1: patch perm[k] carries bit k mod N (a key permutation).
PatchBits SurfacePatchBits(const std::string& key, std::size_t patches, std::size_t bits);
/// Version 2: every layer carries each bit P / (L N) times, and a bit's
/// patches are spread over the surface (see the top). Needs P / L a
/// multiple of bits.
PatchBits SpreadPatchBits(const std::string& key, const SurfacePatches& p, std::size_t bits);
/// The smallest distance between two patch centres of one bit (infinite
/// for a bit with one patch): how well the assignment spreads it.
double ReplicaSeparation(const SurfacePatches& p, const PatchBits& pb, std::size_t bit);

struct SurfacePrivateRecord
{
  RegistrationReference reference;
  SurfacePatches patches;
  std::vector<double> samples; // xyz, original pose
  std::vector<double> normals; // unit, one per sample
  // Per sample, how far Laplacian smoothing of the original (lambda 0.1,
  // kSmoothingTemplates[t] iterations) moves it along its normal: the
  // reading's nuisance terms (smoothing is linear, so a smoothed copy is
  // the smoothed original plus the smoothed bumps).
  std::vector<std::vector<double>> templates;
  std::size_t bits = 0;
  double strength = 0; // % of the diagonal
  std::size_t vertices = 0, faces = 0;
  int version = 2; // 1: one layer, patches by a plain key permutation
};

/// The record as signed JSON text ("mac": HMAC-SHA-256 under a subkey,
/// purpose "surface-record-mac"; never the key). Samples and normals are
/// kept as integers: coordinates in 2^-24 of the diagonal from the
/// registration centre, normals in 2^-15.
std::string WriteSurfaceRecord(const SurfacePrivateRecord& r, const std::string& key);
/// The record re-signed under key (for the fuzzer: the checks behind the
/// MAC). Throws InputError.
std::string ResignSurfaceRecord(const std::string& text, const std::string& key);
/// Parse, authenticate and check. Throws InputError with a reason.
SurfacePrivateRecord ReadSurfaceRecord(const std::string& text, const std::string& key);

struct SurfacePrivateEmbedResult
{
  std::vector<double> xyz;
  std::vector<int> patch_of;   // per vertex
  std::vector<double> bump;    // per vertex: the displacement along the normal
  SurfacePrivateRecord record; // without the registration reference
  // Bits none of whose patches has the samples a reading fits (8: patches
  // of fewer vertices, too many bits for the mesh): they read 0 even on
  // the unattacked copy.
  std::size_t unreadable_bits = 0;
};

/// Embeds bits into the mesh. Throws InputError for a mesh with fewer
/// vertices than patches or without faces, std::invalid_argument for
/// options out of range.
SurfacePrivateEmbedResult SurfacePrivateEmbed(const TriMeshView& mesh,
  const std::vector<std::uint8_t>& bits,
  const std::string& key,
  const SurfacePrivateOptions& options);

struct SurfacePrivateReading
{
  std::vector<double> soft;    // N
  std::vector<int> patch_of;   // per vertex of the suspect
  std::size_t samples_met = 0; // samples whose line met the suspect
  std::size_t patches_read = 0;
};

/// Reads a suspect already in the original's pose. max_offset: the
/// farthest crossing taken (same units as the mesh).
SurfacePrivateReading SurfacePrivateRead(const TriMeshView& posed,
  const SurfacePrivateRecord& record,
  const std::string& key,
  double max_offset,
  const ParallelFor& parallel = SequentialFor);
} // namespace meshmark
