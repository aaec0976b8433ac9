// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkAttack
 * @brief Base of the attacks that work on a clean triangle mesh: it reads
 * the input's triangles (an error names the sanitize stage when the input
 * has other cells) and hands them to the attack.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkPolyDataAlgorithm.h"

namespace meshmark
{
struct TriMesh;
}

class MESHMARKATTACKS_EXPORT vtkMeshMarkAttack : public vtkPolyDataAlgorithm
{
public:
  vtkTypeMacro(vtkMeshMarkAttack, vtkPolyDataAlgorithm);

  /// Seed of the attack's randomness (unused by deterministic attacks).
  /// Default: 0.
  vtkSetClampMacro(Seed, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(Seed, vtkIdType);

protected:
  vtkMeshMarkAttack() = default;
  ~vtkMeshMarkAttack() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Fill output from input, whose triangles are `mesh`. Throw
  /// std::exception on failure.
  virtual void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) = 0;

  vtkIdType Seed = 0;

private:
  vtkMeshMarkAttack(const vtkMeshMarkAttack&) = delete;
  void operator=(const vtkMeshMarkAttack&) = delete;
};
