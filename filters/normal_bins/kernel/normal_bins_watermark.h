// SPDX-License-Identifier: GPL-3.0-or-later
// The Benedens 1999 normal-bin watermark (steps E3 and R4): each bit moves
// the centre of mass of one bin's face normals, in the bin's 2D map, to the
// right (1) or the left (0) of where it was, by moving vertices.
//
// Embedding follows the paper's pseudocode: `iterations` passes over the
// vertices that touch a marked face; per vertex `refinements` derivative-free
// searches (nlopt, Nelder-Mead by default) of the paper's cost within a box
// of half-width delta around the vertex. The cost of a position is the
// largest cost over the vertex's faces:
//   - a face outside the marked bins: 2 when its normal turned more than
//     alpha from the original (and, our addition, when it would enter a
//     marked bin, which would change that bin's centre of mass);
//   - a marked face: 2 when it turned more than beta or left its bin, else
//     c = w1 |r - r_init| + w2 c2(diff), with r the distance to the bin
//     centre in the 2D map (radius units) and
//       diff = x' - x (bit 1) or x - x' (bit 0),
//     c2 = Delta_max - diff for 0 <= diff <= Delta_max, 1 for
//     -Delta_max <= diff < 0, 2 beyond. The paper's equation (1) has the
//     sign the other way round, which rewards moves to the left for a 1 and
//     contradicts its retrieval rule (bit 1 when the centre of mass moved
//     right); we read it so that a positive diff is the wanted direction.
//
// Extraction: the same bins, 2D maps and frames (from the owner's record);
// soft value = (cx - cx_original) / Delta_max, positive for a 1.
#pragma once

#include "mesh/mesh_types.h"
#include "mesh/parallel_for.h"
#include "normal_bins.h"

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace meshmark
{
/// The bins as the owner records them: all n candidates.
struct NormalBinLayout
{
  std::vector<Direction> centres;
  std::vector<double> radii;              // radians
  std::vector<BinFrame> frames;           // 2D axes of each bin (rotated for equal regions)
  std::vector<std::array<double, 2>> com; // original centre of mass, radius units
  std::vector<std::size_t> faces;         // faces in the bin at embedding
  std::vector<unsigned char> eligible;    // may carry a bit
  bool area_weighted = false;             // centres of mass weighted by face area
};

enum class SimplexAlgorithm
{
  NelderMead, // the paper's downhill simplex (default)
  Subplex,
  Cobyla,
  Bobyqa,
  Praxis
};
/// "neldermead", "sbplx", "cobyla", "bobyqa", "praxis"; throws otherwise.
SimplexAlgorithm ParseSimplexAlgorithm(const std::string& name);
/// The name ParseSimplexAlgorithm reads back.
const char* SimplexAlgorithmName(SimplexAlgorithm a);

/// The strength Delta_max: the paper's default, the largest accepted (past
/// 1 the paper's cost rewards pushing the wrong way), the calibration's top.
constexpr double kNormalBinDefaultDeltaMax = 0.3;
constexpr double kNormalBinMaxDeltaMax = 1.0;
constexpr double kNormalBinCalibrationCeiling = 1.0;

struct NormalBinOptions
{
  double delta_max =
    kNormalBinDefaultDeltaMax; // the strength: largest x shift of a normal, radius units
  double alpha_deg = 5;        // largest turn of a normal outside the marked bins
  double beta_deg = 10;        // largest turn of a normal in a marked bin
  double w1 = 0.4, w2 = 0.6;
  int iterations = 3;
  int refinements = 2;
  double search_range = 0.1; // delta, in mean edge lengths
  bool reduce_range = false; // halve delta after each iteration
  SimplexAlgorithm algorithm = SimplexAlgorithm::NelderMead;
  int max_evaluations = 40; // per search
  bool mean_cost = false;   // mean over the faces instead of the maximum
  /// alpha, beta and delta scale with delta_max / 0.3 (the paper's value), so
  /// that the strength sets the distortion: at 0.3 they are as given.
  bool scale_constraints = true;
};

/// Options for the bin choice with a preference for bins that survive.
struct BinEligibility
{
  bool prefer_stable = false;       // off: every bin with min_faces_plain faces is eligible
  std::size_t min_faces_plain = 4;  // fewer faces can rarely move their centre of mass
  std::size_t min_faces = 10;       // prefer_stable
  double max_border_fraction = 0.5; // faces beyond 0.85 of the radius
  double max_roughness_ratio = 1.5; // mean normal turn to neighbours / median
  /// Bins to avoid (another mark's candidate bins): a bin whose cone
  /// overlaps one of these is not eligible.
  std::vector<Direction> avoid_centres;
  std::vector<double> avoid_radii;
};

/// Unit normals (oriented faces) and areas of the mesh.
struct FaceNormals
{
  std::vector<double> normal; // 3 per face
  std::vector<double> area;
};
FaceNormals ComputeFaceNormals(const TriMeshView& mesh);

/// The layout of the mesh for these centres and radii: frames, original
/// centres of mass, face counts and eligibility. With equal_regions, each
/// frame is turned about its centre so that the centre of mass lies on the
/// y axis: the dividing line x = cx then halves the bin.
NormalBinLayout MakeNormalBinLayout(const TriMeshView& oriented,
  const std::vector<Direction>& centres,
  const std::vector<double>& radii,
  bool area_weighted,
  bool equal_regions,
  const BinEligibility& eligibility,
  const ParallelFor& parallel = SequentialFor);

/// MakeNormalBinLayout for m bits: when fewer than m bins hold
/// min_faces_plain faces (and prefer_stable is off), smaller non-empty
/// bins are made eligible too and *relaxed is set. The embed filter and
/// the binning filter choose bins through this, so they agree.
NormalBinLayout MakeNormalBinLayoutFor(std::size_t m,
  const TriMeshView& oriented,
  const std::vector<Direction>& centres,
  const std::vector<double>& radii,
  bool area_weighted,
  bool equal_regions,
  BinEligibility eligibility,
  bool* relaxed = nullptr,
  const ParallelFor& parallel = SequentialFor);

/// The m bins that carry bits, in bit order: the first m eligible bins of
/// the key's permutation of all n. Throws when fewer than m are eligible.
std::vector<std::size_t> SelectEligibleBins(const std::string& key,
  const std::vector<unsigned char>& eligible,
  std::size_t m);

/// Centre of mass of each bin (2D, radius units) for the current normals;
/// faces: bin of each face (AssignToBins). count: faces per bin.
std::vector<std::array<double, 2>> BinCentresOfMass(const FaceNormals& n,
  const std::vector<int>& face_bin,
  const NormalBinLayout& layout,
  std::vector<std::size_t>* count = nullptr);

struct NormalBinEmbedResult
{
  std::vector<double> xyz;     // 3 V: the marked coordinates
  std::vector<int> face_bin;   // F: bin of each face after embedding, -1 none
  std::vector<int> vertex_bin; // V: marked bin the vertex was optimised for, -1 none
  std::vector<double> shift;   // per bit: achieved (cx - cx0) toward the bit, radius units
  std::size_t unreached = 0;   // bits whose shift is not positive
  std::size_t optimised_vertices = 0;
  std::size_t evaluations = 0;
  std::size_t colours = 0; // groups of independent vertices
};

/// Embed bits[i] into bin selected[i]. `oriented` has the E1 orientation;
/// only its coordinates change. The vertices of a pass are visited in
/// groups that share no face (a greedy colouring in index order); within a
/// group they are independent, so `parallel` may run them on any number of
/// threads with the same result.
/// Inputs: oriented, V vertices and F triangles (0 <= tri[i] < V);
/// layout, B candidate bins (MakeNormalBinLayoutFor on this mesh, B <
/// 65535); selected, N distinct bins in [0, B); bits, N values 0/1.
/// Preconditions: 0 < options.delta_max <= 1. Throws
/// std::invalid_argument otherwise. Bits whose bin's centre of mass does
/// not move toward them are counted in `unreached`, not an error.
NormalBinEmbedResult NormalBinEmbed(const TriMeshView& oriented,
  const NormalBinLayout& layout,
  const std::vector<std::size_t>& selected,
  const std::vector<unsigned char>& bits,
  const NormalBinOptions& options,
  const ParallelFor& parallel = SequentialFor);

/// The per-face diagnostic arrays: "BinId" (the face's bin, -1 none) and
/// "BitIndex" (the bit its bin carries, -1 none).
std::vector<std::pair<std::string, std::vector<int>>> FaceBinArrays(
  const std::vector<int>& face_bin,
  const std::vector<std::size_t>& selected,
  std::size_t num_bins);

struct NormalBinReading
{
  std::vector<double> soft;       // per bit, (cx - cx0) / delta_max; 0 for an empty bin
  std::vector<std::size_t> faces; // per bit, faces in the bin
  std::vector<int> face_bin;
};
/// R3-R4 on a mesh in the original's pose (oriented by E1).
NormalBinReading NormalBinRead(const TriMeshView& oriented,
  const NormalBinLayout& layout,
  const std::vector<std::size_t>& selected,
  double delta_max);
} // namespace meshmark
