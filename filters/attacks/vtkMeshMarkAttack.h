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

#include <string>

namespace meshmark
{
struct TriMesh;
}

class MESHMARKATTACKS_EXPORT vtkMeshMarkAttack : public vtkPolyDataAlgorithm
{
public:
  vtkTypeMacro(vtkMeshMarkAttack, vtkPolyDataAlgorithm);

  /// Seed of the attack's randomness (unused by deterministic attacks), in
  /// [0, 2^63). Default: 0.
  vtkSetMacro(Seed, vtkIdType);
  vtkGetMacro(Seed, vtkIdType);

  /// Levels as a time series (attacks with a numeric level: simplify,
  /// cluster, crop, remesh): "10 30 50 70" gives one time step per level,
  /// step k applying the k-th instead of the level property, so that
  /// ParaView scrubs through them. Default: empty (none).
  vtkSetStdStringFromCharMacro(LevelSeries);
  vtkGetCharFromStdStringMacro(LevelSeries);
  /// The seeds of those steps, one per level (empty: Seed for all).
  vtkSetStdStringFromCharMacro(SeedSeries);
  vtkGetCharFromStdStringMacro(SeedSeries);

protected:
  vtkMeshMarkAttack() = default;
  ~vtkMeshMarkAttack() override = default;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The member a level series sets (nullptr: the attack takes none).
  virtual double* LevelMember() { return nullptr; }
  /// Checks the attack's own properties against their descriptions'
  /// domains (attacks_params.h, CheckDomains); false after an error. A
  /// level series' level is checked in its member.
  virtual bool CheckProperties(const std::string& context) = 0;

  /// Fill output from input, whose triangles are `mesh`. Throw
  /// std::exception on failure.
  virtual void Attack(vtkPolyData* input, const meshmark::TriMesh& mesh, vtkPolyData* output) = 0;

  vtkIdType Seed = 0;
  std::string LevelSeries, SeedSeries;

private:
  vtkMeshMarkAttack(const vtkMeshMarkAttack&) = delete;
  void operator=(const vtkMeshMarkAttack&) = delete;
};
