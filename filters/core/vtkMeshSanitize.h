// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshSanitize
 * @brief Makes a clean triangle mesh of any polygonal input and reports its
 * topology before and after.
 *
 * Triangulates polygons and strips (fan from each polygon's first corner),
 * optionally merges coincident vertices, drops degenerate faces (a vertex
 * repeated), duplicate faces (same vertex set as an earlier face) and
 * unreferenced vertices. Lines and vertex cells are dropped. Point and cell
 * data follow their vertices and faces. Input with non-finite coordinates is
 * an error (vtkErrorMacro, empty output).
 */
#pragma once

#include "MeshMarkCoreModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <memory>
#include <vector>

namespace meshmark
{
struct MeshReport;
}

class MESHMARKCORE_EXPORT vtkMeshSanitize : public vtkPolyDataAlgorithm
{
public:
  static vtkMeshSanitize* New();
  vtkTypeMacro(vtkMeshSanitize, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Merge vertices with equal coordinates (or within MergeTolerance).
  /// Default: off (the mesh keeps its vertex count).
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkBooleanMacro(MergePoints, bool);

  /// Merge tolerance as a fraction of the bounding-box diagonal; 0 merges
  /// exactly equal coordinates only. Default: 0.
  vtkSetMacro(MergeTolerance, double);
  vtkGetMacro(MergeTolerance, double);

  /// Drop faces with the same vertex set as an earlier face. Default: on.
  vtkSetMacro(DropDuplicateFaces, bool);
  vtkGetMacro(DropDuplicateFaces, bool);
  vtkBooleanMacro(DropDuplicateFaces, bool);

  /// Compute the topology reports (GetInputReport, GetOutputReport): edge
  /// and component counts cost about as much again as the clean-up itself,
  /// so only `meshmark info` and the bench ask for them. Default: off.
  vtkSetMacro(ComputeReports, bool);
  vtkGetMacro(ComputeReports, bool);
  vtkBooleanMacro(ComputeReports, bool);

#ifndef __VTK_WRAP__
  /// Topology of the input as read and of the output (valid after Update
  /// with ComputeReports on; all zero otherwise).
  const meshmark::MeshReport& GetInputReport() const;
  const meshmark::MeshReport& GetOutputReport() const;
  /// For every input point, the output point it became (through its
  /// representative when merged), or -1 when it was dropped (valid after
  /// Update). vtkMeshMarkRestore uses it to put a marked copy's points
  /// back into the input's own structure.
  const std::vector<vtkIdType>& GetPointTargets() const
  {
    return this->PointTargets;
  }
#endif

protected:
  vtkMeshSanitize();
  ~vtkMeshSanitize() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkMeshSanitize(const vtkMeshSanitize&) = delete;
  void operator=(const vtkMeshSanitize&) = delete;
  bool MergePoints = false;
  double MergeTolerance = 0.0;
  bool DropDuplicateFaces = true;
  bool ComputeReports = false;
  std::unique_ptr<meshmark::MeshReport> InputReport, OutputReport;
  std::vector<vtkIdType> PointTargets;
};
