// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSimilarityAttack.h"

#include "attacks/attack_similarity.h"
#include "geometry/mesh_geometry.h"

#include "polydata_access.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkSimilarityAttack);

void vtkSimilarityAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Seed: " << this->Seed << "\n";
}

int vtkSimilarityAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkPolyData* input = vtkPolyData::GetData(inVec[0]);
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  output->ShallowCopy(input);
  if (!input->GetPoints())
    return 1;
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<double> xyz = meshmark::PointsOf(input);
  const auto sim = meshmark::DrawSimilarity(
    this->Seed, meshmark::MeanDistanceToCentroid(xyz.data(), static_cast<std::size_t>(n)));
  meshmark::ApplySimilarity(xyz.data(), static_cast<std::size_t>(n), sim);
  meshmark::CopyWithPoints(input, xyz, output);
  return 1;
}
