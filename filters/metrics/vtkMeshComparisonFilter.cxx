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
  meshmark::AcceptSurfaces(info);
  return 1;
}

bool vtkMeshComparisonFilter::GetTriangles(vtkInformationVector** inVec,
  meshmark::TriMesh& a,
  meshmark::TriMesh& b,
  vtkSmartPointer<vtkPolyData>& distortedSurface)
{
  vtkSmartPointer<vtkPolyData> mergedReference;
  vtkPolyData* reference = meshmark::InputSurface(this, inVec[0], mergedReference);
  vtkPolyData* distorted = meshmark::InputSurface(this, inVec[1], distortedSurface);
  if (!reference || !distorted)
    return false;
  distortedSurface = distorted;
  std::string why = meshmark::TrianglesFromPolyData(reference, a);
  if (why.empty())
    why = meshmark::TrianglesFromPolyData(distorted, b);
  if (!why.empty())
  {
    vtkErrorMacro(<< why);
    return false;
  }
  return true;
}
