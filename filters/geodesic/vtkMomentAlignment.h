// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMomentAlignment
 * @brief Volume-moment alignment (Luo & Bors 2011, III-A): moves the mesh
 * into its moment frame, or back.
 *
 * Forward: the output is the mesh with points y = R (x - c), c the centre of
 * mass of the solid and R's rows the principal axes by decreasing second
 * moment, right-handed, e1 and e2 signed so that the third-order moments
 * along them are positive (see volume_moments.h). Field data:
 * AlignmentMatrix (the 4x4 world -> aligned matrix, row-major),
 * AlignmentSkewness (normalised third moments along e1, e2, e3: near zero
 * the sign is unstable), AlignmentMass (volume, or area for the surface
 * option) and AlignmentSurfaceMoments (1 with Domain = SURFACE).
 *
 * Open meshes enclose no volume: their holes are closed for the moments
 * only, by a cone from each unmatched edge to the mean of those edges'
 * vertices (see volume_moments.h), with a warning naming the number of
 * closing triangles; small holes (a simplification's few boundary edges)
 * then change the frame negligibly.
 *
 * Inverse: applies the inverse of the AlignmentMatrix found in the input's
 * field data (an error when it has none), bringing an aligned mesh back.
 */
#pragma once

#include "MeshMarkGeodesicModule.h"
#include "vtkPolyDataAlgorithm.h"

class MESHMARKGEODESIC_EXPORT vtkMomentAlignment : public vtkPolyDataAlgorithm
{
public:
  static vtkMomentAlignment* New();
  vtkTypeMacro(vtkMomentAlignment, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum
  {
    VOLUME = 0,
    SURFACE = 1
  };
  /// Moments of the solid (VOLUME, default; holes closed by cones) or of the
  /// surface with uniform area density (SURFACE).
  vtkSetMacro(Domain, int);
  vtkGetMacro(Domain, int);

  /// Undo an alignment instead (reads AlignmentMatrix). Default: off.
  vtkSetMacro(Inverse, bool);
  vtkGetMacro(Inverse, bool);
  vtkBooleanMacro(Inverse, bool);

protected:
  vtkMomentAlignment();
  ~vtkMomentAlignment() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMomentAlignment(const vtkMomentAlignment&) = delete;
  void operator=(const vtkMomentAlignment&) = delete;
  int Domain = VOLUME;
  bool Inverse = false;
};
