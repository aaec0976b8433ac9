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

#include <string>

class MESHMARKATTACKS_EXPORT vtkSimplifyAttack : public vtkMeshMarkAttack
{
public:
  static vtkSimplifyAttack* New();
  vtkTypeMacro(vtkSimplifyAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Percentage of the faces removed. Default: 50.
  vtkSetMacro(Percent, double);
  vtkGetMacro(Percent, double);

  /// 0 = QEM (VTK, default), 1 = Lindstrom-Turk (CGAL).
  vtkSetMacro(Method, int);
  vtkGetMacro(Method, int);

protected:
  vtkSimplifyAttack() = default;
  ~vtkSimplifyAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  double* LevelMember() override { return &this->Percent; }
  bool CheckProperties(const std::string& context) override;

private:
  vtkSimplifyAttack(const vtkSimplifyAttack&) = delete;
  void operator=(const vtkSimplifyAttack&) = delete;
  double Percent = 50.0;
  int Method = 0;
};
