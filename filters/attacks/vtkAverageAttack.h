// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkAverageAttack
 * @brief Collusion: two licensees average their copies of the same model
 * vertex by vertex. Output: input 0 with each point moved to
 * (1 - Weight) p0 + Weight p1, p1 the same vertex of input 1 (the copies
 * must have the same vertices, as two marked copies of one model do).
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkPolyDataAlgorithm.h"

class MESHMARKATTACKS_EXPORT vtkAverageAttack : public vtkPolyDataAlgorithm
{
public:
  static vtkAverageAttack* New();
  vtkTypeMacro(vtkAverageAttack, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Weight of the second copy, in [0, 1]. Default: 0.5 (the average).
  vtkSetMacro(Weight, double);
  vtkGetMacro(Weight, double);

protected:
  vtkAverageAttack();
  ~vtkAverageAttack() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkAverageAttack(const vtkAverageAttack&) = delete;
  void operator=(const vtkAverageAttack&) = delete;
  double Weight = 0.5;
};
