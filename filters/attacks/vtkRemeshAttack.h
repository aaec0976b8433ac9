// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkRemeshAttack
 * @brief Isotropic remeshing (CGAL) to a target edge length of EdgeFactor times the mean edge
 * length.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkRemeshAttack : public vtkMeshMarkAttack
{
public:
  static vtkRemeshAttack* New();
  vtkTypeMacro(vtkRemeshAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Target edge length / mean edge length. Default: 1.
  vtkSetMacro(EdgeFactor, double);
  vtkGetMacro(EdgeFactor, double);

protected:
  vtkRemeshAttack() = default;
  ~vtkRemeshAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  double* LevelMember() override { return &this->EdgeFactor; }
  bool CheckProperties(const std::string& context) override;

private:
  vtkRemeshAttack(const vtkRemeshAttack&) = delete;
  void operator=(const vtkRemeshAttack&) = delete;
  double EdgeFactor = 1.0;
};
