// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkCropAttack
 * @brief Benchmark cropping: removes the part beyond a plane whose normal is drawn from Seed,
 * placed so that Percent % of the vertices go (with the faces that use them).
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkCropAttack : public vtkMeshMarkAttack
{
public:
  static vtkCropAttack* New();
  vtkTypeMacro(vtkCropAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Percentage of the vertices removed. Default: 10.
  vtkSetMacro(Percent, double);
  vtkGetMacro(Percent, double);

protected:
  vtkCropAttack() = default;
  ~vtkCropAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  double* LevelMember() override { return &this->Percent; }
  bool CheckProperties(const std::string& context) override;

private:
  vtkCropAttack(const vtkCropAttack&) = delete;
  void operator=(const vtkCropAttack&) = delete;
  double Percent = 10.0;
};
