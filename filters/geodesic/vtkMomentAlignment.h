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
 * fallback) and AlignmentSurfaceMoments (1 when the surface fallback ran).
 *
 * Open or inconsistently oriented meshes enclose no volume: with Domain =
 * AUTO the moments of the surface are used instead, with a warning.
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
    AUTO = 0,
    VOLUME = 1,
    SURFACE = 2
  };
  /// Moments of the solid (VOLUME), of the surface (SURFACE), or the solid
  /// when the mesh is closed and the surface otherwise (AUTO, default).
  vtkSetClampMacro(Domain, int, AUTO, SURFACE);
  vtkGetMacro(Domain, int);

  /// Undo an alignment instead (reads AlignmentMatrix). Default: off.
  vtkSetMacro(Inverse, bool);
  vtkGetMacro(Inverse, bool);
  vtkBooleanMacro(Inverse, bool);

protected:
  vtkMomentAlignment();
  ~vtkMomentAlignment() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMomentAlignment(const vtkMomentAlignment&) = delete;
  void operator=(const vtkMomentAlignment&) = delete;
  int Domain = AUTO;
  bool Inverse = false;
};
