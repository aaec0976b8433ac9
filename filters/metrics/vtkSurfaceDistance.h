// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkSurfaceDistance
 * @brief Surface-to-surface distances as the Metro tool measures them:
 * area-uniform samples on each surface, the distance of each to the closest
 * point on the other surface's triangles (not its vertices), both ways.
 *
 * Input 0 is the reference, input 1 the distorted mesh. Results (after
 * Update) are in percent of the reference's bounding-box diagonal:
 * MRMS = max(RMS A->B, RMS B->A) over the area samples; Hausdorff = max of
 * the one-sided maxima over the samples and the vertices (Metro samples
 * vertices too, and a maximum usually sits at one).
 * The output is the distorted mesh with a point array "SurfaceDistance"
 * (each vertex's distance to the reference surface, in model units).
 */
#pragma once

#include "MeshMarkMetricsModule.h"
#include "vtkMeshComparisonFilter.h"

class MESHMARKMETRICS_EXPORT vtkSurfaceDistance : public vtkMeshComparisonFilter
{
public:
  static vtkSurfaceDistance* New();
  vtkTypeMacro(vtkSurfaceDistance, vtkMeshComparisonFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Samples per surface. Default: 200000.
  vtkSetMacro(NumberOfSamples, int);
  vtkGetMacro(NumberOfSamples, int);

  /// Seed of the sampling. Default: 0.
  vtkSetMacro(Seed, vtkIdType);
  vtkGetMacro(Seed, vtkIdType);

  /// Results in percent of the reference's bounding-box diagonal.
  vtkGetMacro(MRMS, double);
  vtkGetMacro(Hausdorff, double);
  vtkGetMacro(RmsReferenceToDistorted, double);
  vtkGetMacro(RmsDistortedToReference, double);
  vtkGetMacro(MaxReferenceToDistorted, double);
  vtkGetMacro(MaxDistortedToReference, double);
  /// The reference's bounding-box diagonal (model units).
  vtkGetMacro(Diagonal, double);

protected:
  vtkSurfaceDistance() = default;
  ~vtkSurfaceDistance() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkSurfaceDistance(const vtkSurfaceDistance&) = delete;
  void operator=(const vtkSurfaceDistance&) = delete;
  int NumberOfSamples = 200000;
  vtkIdType Seed = 0;
  double MRMS = 0, Hausdorff = 0;
  double RmsReferenceToDistorted = 0, RmsDistortedToReference = 0;
  double MaxReferenceToDistorted = 0, MaxDistortedToReference = 0;
  double Diagonal = 0;
};
