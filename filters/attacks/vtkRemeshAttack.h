// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkRemeshAttack
 * @brief Isotropic remeshing (CGAL) to a target edge length of EdgeFactor times the mean edge
 * length.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

class MESHMARKATTACKS_EXPORT vtkRemeshAttack : public vtkMeshMarkAttack
{
public:
  static vtkRemeshAttack* New();
  vtkTypeMacro(vtkRemeshAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Target edge length / mean edge length. Default: 1.
  vtkSetClampMacro(EdgeFactor, double, 0.5, 100.0);
  vtkGetMacro(EdgeFactor, double);

protected:
  vtkRemeshAttack() = default;
  ~vtkRemeshAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  double* LevelMember(double& min, double& max) override
  {
    min = 0.1;
    max = 100.0;
    return &this->EdgeFactor;
  }

private:
  vtkRemeshAttack(const vtkRemeshAttack&) = delete;
  void operator=(const vtkRemeshAttack&) = delete;
  double EdgeFactor = 1.0;
};
