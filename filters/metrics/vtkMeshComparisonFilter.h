// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshComparisonFilter
 * @brief Base of the filters that compare a distorted mesh (input 1) with a
 * reference (input 0): the two-input plumbing and reading both meshes'
 * triangles.
 */
#pragma once

#include "MeshMarkMetricsModule.h"
#include "vtkPolyDataAlgorithm.h"
#include "vtkSmartPointer.h"

namespace meshmark
{
struct TriMesh;
}

class MESHMARKMETRICS_EXPORT vtkMeshComparisonFilter : public vtkPolyDataAlgorithm
{
public:
  vtkTypeMacro(vtkMeshComparisonFilter, vtkPolyDataAlgorithm);

  /// Connects the reference (input 0) and the distorted mesh (input 1).
  void SetReferenceData(vtkPolyData* reference);
  void SetDistortedData(vtkPolyData* distorted);

protected:
  vtkMeshComparisonFilter();
  ~vtkMeshComparisonFilter() override = default;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  /// Reads both inputs' triangles (each a vtkPolyData or a multiblock of
  /// them, appended) and keeps the distorted surface; false (after
  /// vtkErrorMacro) when either is not a triangle mesh.
  bool GetTriangles(vtkInformationVector** inVec,
    meshmark::TriMesh& reference,
    meshmark::TriMesh& distorted,
    vtkSmartPointer<vtkPolyData>& distortedSurface);

private:
  vtkMeshComparisonFilter(const vtkMeshComparisonFilter&) = delete;
  void operator=(const vtkMeshComparisonFilter&) = delete;
};
