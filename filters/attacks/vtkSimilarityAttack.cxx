// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSimilarityAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "attacks/attack_similarity.h"
#include "geometry/mesh_geometry.h"

#include "polydata_access.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkSimilarityAttack);

void vtkSimilarityAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Seed: " << this->Seed << "\n";
}

int vtkSimilarityAttack::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkSimilarityAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  if (!meshmark::CheckDomains(this,
        meshmark::attack_params::Similarity(),
        { { "Seed", static_cast<double>(this->Seed) } }))
    return 0;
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
