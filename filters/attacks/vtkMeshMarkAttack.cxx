// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkAttack.h"

#include "MeshMarkPolyDataAccess.h"

#include "vtkInformationVector.h"
#include "vtkPolyData.h"

#include <exception>

int vtkMeshMarkAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkPolyData* input = vtkPolyData::GetData(inVec[0]);
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  meshmark::TriMesh mesh;
  const std::string why = meshmark::TrianglesFromPolyData(input, mesh);
  if (!why.empty())
  {
    vtkErrorMacro(<< why);
    return 0;
  }
  try
  {
    this->Attack(input, mesh, output);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< this->GetClassName() << ": " << e.what());
    output->Initialize();
    return 0;
  }
  return 1;
}
