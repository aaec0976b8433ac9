// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshoptSimplifyAttack
 * @brief Deployment attack: meshoptimizer's simplifier (the library behind
 * gltfpack) keeping Percent % of the triangles.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkMeshoptSimplifyAttack : public vtkMeshMarkAttack
{
public:
  static vtkMeshoptSimplifyAttack* New();
  vtkTypeMacro(vtkMeshoptSimplifyAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Percentage of the triangles kept, in (0, 100]. Default: 50.
  vtkSetMacro(Percent, double);
  vtkGetMacro(Percent, double);

protected:
  vtkMeshoptSimplifyAttack() = default;
  ~vtkMeshoptSimplifyAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  bool CheckProperties(const std::string& context) override;

private:
  vtkMeshoptSimplifyAttack(const vtkMeshoptSimplifyAttack&) = delete;
  void operator=(const vtkMeshoptSimplifyAttack&) = delete;
  double Percent = 50;
};
