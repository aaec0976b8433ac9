// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkSincSmoothAttack
 * @brief Windowed-sinc smoothing (VTK's vtkWindowedSincPolyDataFilter, a Taubin-like low-pass
 * filter), an extra smoothing attack beside the benchmark's Laplacian.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkSincSmoothAttack : public vtkMeshMarkAttack
{
public:
  static vtkSincSmoothAttack* New();
  vtkTypeMacro(vtkSincSmoothAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Iterations. Default: 20.
  vtkSetMacro(Iterations, int);
  vtkGetMacro(Iterations, int);

  /// Pass band. Default: 0.1.
  vtkSetMacro(PassBand, double);
  vtkGetMacro(PassBand, double);

protected:
  vtkSincSmoothAttack() = default;
  ~vtkSincSmoothAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  bool CheckProperties(const std::string& context) override;

private:
  vtkSincSmoothAttack(const vtkSincSmoothAttack&) = delete;
  void operator=(const vtkSincSmoothAttack&) = delete;
  int Iterations = 20;
  double PassBand = 0.1;
};
