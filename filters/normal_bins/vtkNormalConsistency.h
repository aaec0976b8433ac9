// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkNormalConsistency
 * @brief Consistent face orientation (Benedens 1999, E1), with the unit
 * face normals as cell array Normals.
 *
 * Rule CONNECTIVITY (default): orientation propagated across edges shared
 * by two faces, then each connected piece made outward (positive signed
 * volume). Rule CENTRE (the paper's): every face turned so that its normal
 * points away from the vertex centre of mass; right for convex objects
 * only. See normal_orientation.h. Field data: OrientationFlipped (faces
 * reversed), OrientationComponents (pieces, connectivity rule),
 * OrientationNearTangent (centre rule: faces within 5 degrees of tangent to
 * the ray from the centre, whose choice small attacks flip).
 */
#pragma once

#include "MeshMarkNormalBinsModule.h"
#include "vtkPolyDataAlgorithm.h"

class MESHMARKNORMALBINS_EXPORT vtkNormalConsistency : public vtkPolyDataAlgorithm
{
public:
  static vtkNormalConsistency* New();
  vtkTypeMacro(vtkNormalConsistency, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum
  {
    CONNECTIVITY = 0,
    CENTRE = 1
  };
  vtkSetMacro(Rule, int);
  vtkGetMacro(Rule, int);

  /// Counts of the last run.
  vtkGetMacro(NumberOfFlippedFaces, vtkIdType);
  vtkGetMacro(NumberOfNearTangentFaces, vtkIdType);

protected:
  vtkNormalConsistency();
  ~vtkNormalConsistency() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkNormalConsistency(const vtkNormalConsistency&) = delete;
  void operator=(const vtkNormalConsistency&) = delete;
  int Rule = CONNECTIVITY;
  vtkIdType NumberOfFlippedFaces = 0;
  vtkIdType NumberOfNearTangentFaces = 0;
};
