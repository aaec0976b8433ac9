// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkCropAttack
 * @brief Benchmark cropping: removes the part beyond a plane whose normal is drawn from Seed,
 * placed so that Percent % of the vertices go (with the faces that use them).
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

class MESHMARKATTACKS_EXPORT vtkCropAttack : public vtkMeshMarkAttack
{
public:
  static vtkCropAttack* New();
  vtkTypeMacro(vtkCropAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Percentage of the vertices removed. Default: 10.
  vtkSetClampMacro(Percent, double, 0.0, 99.0);
  vtkGetMacro(Percent, double);

protected:
  vtkCropAttack() = default;
  ~vtkCropAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  double* LevelMember(double& min, double& max) override
  {
    min = 0.0;
    max = 99.0;
    return &this->Percent;
  }

private:
  vtkCropAttack(const vtkCropAttack&) = delete;
  void operator=(const vtkCropAttack&) = delete;
  double Percent = 10.0;
};
