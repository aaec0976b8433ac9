// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkSmoothAttack
 * @brief Benchmark Laplacian smoothing: uniform 1/degree weights, p += Lambda (mean of the
 * neighbours - p), Iterations times (the protocol's rule, which vtkSmoothPolyDataFilter does not
 * follow exactly).
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkSmoothAttack : public vtkMeshMarkAttack
{
public:
  static vtkSmoothAttack* New();
  vtkTypeMacro(vtkSmoothAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Number of iterations N. Default: 10.
  vtkSetMacro(Iterations, int);
  vtkGetMacro(Iterations, int);

  /// Step lambda. Default: 0.1 (the protocol).
  vtkSetMacro(Lambda, double);
  vtkGetMacro(Lambda, double);

protected:
  vtkSmoothAttack() = default;
  ~vtkSmoothAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  bool CheckProperties(const std::string& context) override;

private:
  vtkSmoothAttack(const vtkSmoothAttack&) = delete;
  void operator=(const vtkSmoothAttack&) = delete;
  int Iterations = 10;
  double Lambda = 0.1;
};
