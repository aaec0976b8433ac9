// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkClusterAttack
 * @brief Grid vertex clustering (VTK's vtkQuadricClustering, the "crunch" simplification of
 * Benedens' paper), with the cell size searched so that about Percent % of the faces go.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkMeshMarkAttack.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkClusterAttack : public vtkMeshMarkAttack
{
public:
  static vtkClusterAttack* New();
  vtkTypeMacro(vtkClusterAttack, vtkMeshMarkAttack);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Target percentage of faces removed. Default: 30.
  vtkSetMacro(Percent, double);
  vtkGetMacro(Percent, double);

protected:
  vtkClusterAttack() = default;
  ~vtkClusterAttack() override = default;
  void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) override;
  double* LevelMember() override { return &this->Percent; }
  bool CheckProperties(const std::string& context) override;

private:
  vtkClusterAttack(const vtkClusterAttack&) = delete;
  void operator=(const vtkClusterAttack&) = delete;
  double Percent = 30.0;
};
