// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkSubdivideAttack
 * @brief One iteration of subdivision: midpoint (Scheme 0, VTK's linear subdivision: no geometric
 * change), Loop (Scheme 1, VTK) or sqrt(3) (Scheme 2, CGAL).
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkSubdivideAttack : public vtkMeshMarkAttack
{
public:
  static vtkSubdivideAttack* New();
  vtkTypeMacro(vtkSubdivideAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// 0 = midpoint (default), 1 = Loop, 2 = sqrt(3).
  vtkSetMacro(Scheme, int);
  vtkGetMacro(Scheme, int);

protected:
  vtkSubdivideAttack() = default;
  ~vtkSubdivideAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  bool CheckProperties(const std::string& context) override;

private:
  vtkSubdivideAttack(const vtkSubdivideAttack&) = delete;
  void operator=(const vtkSubdivideAttack&) = delete;
  int Scheme = 0;
};
