// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMSDM2
 * @brief MSDM2 perceptual distortion (Lavoue 2011) of input 1 (distorted)
 * against input 0 (reference): 0 for identical meshes, growing toward 1
 * with visible distortion. Symmetric (both directions averaged), three
 * scales, stabilising constant C (default 1, on curvatures scaled by the
 * reference's largest extent along its principal axes: the paper's largest
 * bounding-box dimension, made rotation-invariant). See msdm2.h for the
 * approximations made. Output: the distorted mesh with a point array
 * "MSDM2Local" (the per-vertex value, distorted against reference).
 */
#pragma once

#include "MeshMarkMetricsModule.h"
#include "vtkMeshComparisonFilter.h"

class MESHMARKMETRICS_EXPORT vtkMSDM2 : public vtkMeshComparisonFilter
{
public:
  static vtkMSDM2* New();
  vtkTypeMacro(vtkMSDM2, vtkMeshComparisonFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Stabilising constant c. Default: 1.
  vtkSetMacro(StabilisingConstant, double);
  vtkGetMacro(StabilisingConstant, double);

  /// Results, after Update.
  vtkGetMacro(MSDM2, double);
  vtkGetMacro(DistortedToReference, double);
  vtkGetMacro(ReferenceToDistorted, double);

protected:
  vtkMSDM2() = default;
  ~vtkMSDM2() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMSDM2(const vtkMSDM2&) = delete;
  void operator=(const vtkMSDM2&) = delete;
  double StabilisingConstant = 1.0;
  double MSDM2 = 0, DistortedToReference = 0, ReferenceToDistorted = 0;
};
