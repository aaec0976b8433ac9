// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkQuantizeAttack
 * @brief Benchmark quantization: per axis the bounding box is split into 2^Bits cells and
 * coordinates are rounded to the nearest grid node.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkQuantizeAttack : public vtkMeshMarkAttack
{
public:
  static vtkQuantizeAttack* New();
  vtkTypeMacro(vtkQuantizeAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Bits R per axis. Default: 9.
  vtkSetMacro(Bits, int);
  vtkGetMacro(Bits, int);

protected:
  vtkQuantizeAttack() = default;
  ~vtkQuantizeAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  bool CheckProperties(const std::string& context) override;

private:
  vtkQuantizeAttack(const vtkQuantizeAttack&) = delete;
  void operator=(const vtkQuantizeAttack&) = delete;
  int Bits = 9;
};
