// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshComparisonFilter.h"

#include "polydata_access.h"

#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkPolyData.h"

vtkMeshComparisonFilter::vtkMeshComparisonFilter()
{
  this->SetNumberOfInputPorts(2);
}

void vtkMeshComparisonFilter::SetReferenceData(vtkPolyData* p)
{
  this->SetInputData(0, p);
}

void vtkMeshComparisonFilter::SetDistortedData(vtkPolyData* p)
{
  this->SetInputData(1, p);
}

int vtkMeshComparisonFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

bool vtkMeshComparisonFilter::GetTriangles(vtkInformationVector** inVec,
  meshmark::TriMesh& a,
  meshmark::TriMesh& b)
{
  std::string why = meshmark::TrianglesFromPolyData(vtkPolyData::GetData(inVec[0]), a);
  if (why.empty())
    why = meshmark::TrianglesFromPolyData(vtkPolyData::GetData(inVec[1]), b);
  if (!why.empty())
  {
    vtkErrorMacro(<< why);
    return false;
  }
  return true;
}
