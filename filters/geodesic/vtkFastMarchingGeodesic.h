// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkFastMarchingGeodesic
 * @brief Geodesic distance from a point on the surface by fast marching
 * (Kimmel & Sethian 1998, obtuse angles split by unfolding; see
 * fast_marching.h). Adds the point array GeodesicDistance.
 *
 * The source is a point inside a triangle: the output of vtkGeodesicSource
 * on input port 1 when connected (its field data names both), else
 * SourceFace and SourcePoint when SourceFace is set, else the key-driven
 * source that vtkGeodesicSource would find with the key (SetKeyText).
 */
#pragma once

#include "MeshMarkGeodesicModule.h"
#include "vtkMeshMarkKeyedAlgorithm.h"

#include <string>

class MESHMARKGEODESIC_EXPORT vtkFastMarchingGeodesic : public vtkMeshMarkKeyedAlgorithm
{
public:
  static vtkFastMarchingGeodesic* New();
  vtkTypeMacro(vtkFastMarchingGeodesic, vtkMeshMarkKeyedAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The triangle holding the source. Default: -1 (use input port 1).
  vtkSetMacro(SourceFace, vtkIdType);
  vtkGetMacro(SourceFace, vtkIdType);
  vtkSetVector3Macro(SourcePoint, double);
  vtkGetVector3Macro(SourcePoint, double);

  /// Split obtuse angles by unfolding (Kimmel & Sethian). Default: on.
  vtkSetMacro(UnfoldObtuse, bool);
  vtkGetMacro(UnfoldObtuse, bool);
  vtkBooleanMacro(UnfoldObtuse, bool);

  /// Obtuse angles split by unfolding in the last run.
  vtkGetMacro(NumberOfSplitAngles, vtkIdType);

protected:
  vtkFastMarchingGeodesic();
  ~vtkFastMarchingGeodesic() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkFastMarchingGeodesic(const vtkFastMarchingGeodesic&) = delete;
  void operator=(const vtkFastMarchingGeodesic&) = delete;
  vtkIdType SourceFace = -1;
  double SourcePoint[3] = { 0, 0, 0 };
  vtkIdType NumberOfSplitAngles = 0;
  bool UnfoldObtuse = true;
};
