// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkRestore
 * @brief A marked copy in the structure the catalogue had: input 0 (the
 * mesh as read) with its points moved where input 1 (the marked sanitized
 * mesh) put them. Polygons stay polygons, unreferenced points and every
 * point and cell array stay; normals (point and cell "Normals") are
 * recomputed from the moved points when the input had them.
 *
 * The point correspondence is the sanitize stage's (run again here on
 * input 0 with the same MergePoints / MergeTolerance): a merged point
 * moves with its representative.
 */
#pragma once

#include "MeshMarkCoreModule.h"
#include "vtkPolyDataAlgorithm.h"

class MESHMARKCORE_EXPORT vtkMeshMarkRestore : public vtkPolyDataAlgorithm
{
public:
  static vtkMeshMarkRestore* New();
  vtkTypeMacro(vtkMeshMarkRestore, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// As the sanitize stage that made input 1. Default: off, 0.
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkSetMacro(MergeTolerance, double);
  vtkGetMacro(MergeTolerance, double);

protected:
  vtkMeshMarkRestore();
  ~vtkMeshMarkRestore() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMeshMarkRestore(const vtkMeshMarkRestore&) = delete;
  void operator=(const vtkMeshMarkRestore&) = delete;
  bool MergePoints = false;
  double MergeTolerance = 0.0;
};
