// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkSimplifyAttack
 * @brief Simplification removing Percent % of the faces: quadric error metric edge collapse
 * (Garland-Heckbert; VTK's vtkQuadricDecimation, Method 0) or CGAL's edge collapse with
 * Lindstrom-Turk cost and placement (Method 1).
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

class MESHMARKATTACKS_EXPORT vtkSimplifyAttack : public vtkMeshMarkAttack
{
public:
  static vtkSimplifyAttack* New();
  vtkTypeMacro(vtkSimplifyAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Percentage of the faces removed. Default: 50.
  vtkSetClampMacro(Percent, double, 0.0, 99.9);
  vtkGetMacro(Percent, double);

  /// 0 = QEM (VTK, default), 1 = Lindstrom-Turk (CGAL).
  vtkSetClampMacro(Method, int, 0, 1);
  vtkGetMacro(Method, int);

protected:
  vtkSimplifyAttack() = default;
  ~vtkSimplifyAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  double* LevelMember(double& min, double& max) override
  {
    min = 0.0;
    max = 99.9;
    return &this->Percent;
  }

private:
  vtkSimplifyAttack(const vtkSimplifyAttack&) = delete;
  void operator=(const vtkSimplifyAttack&) = delete;
  double Percent = 50.0;
  int Method = 0;
};
