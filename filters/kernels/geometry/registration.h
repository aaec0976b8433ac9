// SPDX-License-Identifier: GPL-3.0-or-later
// Registration of a suspect copy to the original's pose (Benedens R2): a
// coarse step from the volume-moment frames (centre, principal axes, scale
// from the volume), trying the axis sign hypotheses (and the axis orders
// when two principal moments are close), then a fine step: ICP of the
// original's reference points onto the suspect's surface (exact closest
// points through a BVH, a similarity solved in closed form, pairs farther
// than 3 median distances trimmed).
#pragma once

#include "mesh/mesh_types.h"

#include <array>
#include <memory>
#include <vector>

namespace meshmark
{
struct MomentTopology;
class TriangleBvh;

/// What the owner keeps of the original for registration.
struct RegistrationReference
{
  std::array<double, 3> centre{};
  std::array<std::array<double, 3>, 3> axes{}; // rows: principal axes, right-handed
  std::array<double, 3> eigenvalues{};
  double scale = 1;           // cube root of the volume
  double diagonal = 1;        // bounding-box diagonal
  std::vector<double> points; // surface samples, xyz interleaved
};

/// The reference of an original: its moment frame and `points` area-uniform
/// surface samples (deterministic: a fixed seed). Precondition: a mesh with
/// faces enclosing a non-zero volume (holes closed by the moments' cones);
/// throws std::invalid_argument otherwise.
/// topology: AnalyseMomentTopology of its triangles, when the caller has it.
RegistrationReference MakeRegistrationReference(const TriMeshView& original,
  std::size_t points = 1024,
  const MomentTopology* topology = nullptr);

struct RegistrationResult
{
  std::array<double, 16> matrix{}; // suspect -> original pose, row-major similarity
  double scale = 1;                // its uniform scale
  double residual = 0;             // RMS reference-to-surface distance / diagonal (inliers)
  double inlier_fraction = 0;      // reference points within the trimming distance
  int hypotheses = 0;              // coarse poses tried
  int iterations = 0;              // ICP iterations of the chosen pose
};

struct RegistrationOptions
{
  int coarse_iterations = 4;     // ICP iterations per coarse hypothesis
  std::size_t coarse_stride = 8; // the hypotheses use every 8th reference point
  int max_iterations = 40;       // stops earlier once a step turns < 1e-7 rad and moves < 1e-7 d
  double trim = 3.0;             // pairs beyond trim * lower-quartile distance are dropped
  std::size_t refined_poses = 3; // coarse poses refined in full while none fits
  double retry_residual = 2e-3;  // above this (of the diagonal): a wider search of poses
};

/// The similarity taking the suspect onto the reference's pose. The suspect
/// may be cropped, simplified, noised or turned; a result with a large
/// residual or a small inlier fraction did not fit (the caller decides).
/// Preconditions: a suspect with faces enclosing a volume, a reference with
/// at least 4 points (throws std::invalid_argument otherwise).
RegistrationResult RegisterToReference(const TriMeshView& suspect,
  const RegistrationReference& reference,
  const RegistrationOptions& options = {});

/// A suspect made ready for registration once (its closest-point search
/// and its moment frame), for registering it onto many references: a trace
/// ranking its candidate models. Throws as RegisterToReference does for
/// the suspect (no faces, no volume). The mesh must outlive the target.
class RegistrationTarget
{
public:
  explicit RegistrationTarget(const TriMeshView& suspect);
  ~RegistrationTarget();
  RegistrationTarget(const RegistrationTarget&) = delete;
  RegistrationTarget& operator=(const RegistrationTarget&) = delete;
  /// The suspect's closest-point search.
  const TriangleBvh& Search() const { return *Bvh; }

private:
  friend RegistrationResult RegisterToReference(const RegistrationTarget&,
    const RegistrationReference&,
    const RegistrationOptions&);
  TriMeshView Mesh;
  std::unique_ptr<TriangleBvh> Bvh;
  std::array<double, 3> Centre{};
  std::array<std::array<double, 3>, 3> Axes{};
  double Volume = 0;
};

/// RegisterToReference of the prepared suspect (the same result).
RegistrationResult RegisterToReference(const RegistrationTarget& suspect,
  const RegistrationReference& reference,
  const RegistrationOptions& options = {});
} // namespace meshmark
