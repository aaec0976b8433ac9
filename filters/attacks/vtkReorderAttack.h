// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkReorderAttack
 * @brief Benchmark reordering: random permutations of the vertex order and
 * of the face order (point and cell data follow), drawn from Seed.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkPolyDataAlgorithm.h"

class MESHMARKATTACKS_EXPORT vtkReorderAttack : public vtkPolyDataAlgorithm
{
public:
  static vtkReorderAttack* New();
  vtkTypeMacro(vtkReorderAttack, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Seed of the permutations. Default: 0.
  vtkSetMacro(Seed, vtkIdType);
  vtkGetMacro(Seed, vtkIdType);

protected:
  vtkReorderAttack() = default;
  ~vtkReorderAttack() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkReorderAttack(const vtkReorderAttack&) = delete;
  void operator=(const vtkReorderAttack&) = delete;
  vtkIdType Seed = 0;
};
