// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkSimilarityAttack
 * @brief Benchmark similarity transform: random rotation (uniform axis,
 * angle 0..360 degrees), translation up to +-5 d per axis, uniform scale
 * 0.1..10 (log-uniform), all drawn from Seed.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkPolyDataAlgorithm.h"

class MESHMARKATTACKS_EXPORT vtkSimilarityAttack : public vtkPolyDataAlgorithm
{
public:
  static vtkSimilarityAttack* New();
  vtkTypeMacro(vtkSimilarityAttack, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Seed of the transform. Default: 0.
  vtkSetMacro(Seed, vtkIdType);
  vtkGetMacro(Seed, vtkIdType);

protected:
  vtkSimilarityAttack() = default;
  ~vtkSimilarityAttack() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkSimilarityAttack(const vtkSimilarityAttack&) = delete;
  void operator=(const vtkSimilarityAttack&) = delete;
  vtkIdType Seed = 0;
};
