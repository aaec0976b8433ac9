// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkAttack.h"

#include "level_series.h"
#include "polydata_access.h"

#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkPolyData.h"

#include <exception>
#include <stdexcept>

int vtkMeshMarkAttack::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outVec)
{
  try
  {
    const auto s = meshmark::ParseLevelSeries(this->LevelSeries, this->SeedSeries);
    double lo, hi;
    if (!s.levels.empty() && !this->LevelMember(lo, hi))
      throw std::invalid_argument(std::string(this->GetClassName()) + " takes no level series");
    meshmark::AdvertiseLevelSteps(outVec->GetInformationObject(0), s.levels.size());
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "level series: " << e.what());
    return 0;
  }
  return 1;
}

int vtkMeshMarkAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkPolyData* input = vtkPolyData::GetData(inVec[0]);
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  // A level series: this step's level (and seed) for this run only.
  double lo = 0, hi = 0;
  double* level = this->LevelMember(lo, hi);
  const double keptLevel = level ? *level : 0;
  const vtkIdType keptSeed = this->Seed;
  try
  {
    const auto s = meshmark::ParseLevelSeries(this->LevelSeries, this->SeedSeries);
    if (!s.levels.empty() && level)
    {
      const std::size_t k =
        meshmark::RequestedLevel(outVec->GetInformationObject(0), s.levels.size());
      if (!(s.levels[k] >= lo && s.levels[k] <= hi))
        throw std::invalid_argument("level " + std::to_string(s.levels[k]) + " is outside [" +
                                    std::to_string(lo) + ", " + std::to_string(hi) + "]");
      *level = s.levels[k];
      if (!s.seeds.empty())
        this->Seed = s.seeds[k];
    }
    this->Attack(input, mesh, output);
  }
  catch (const std::exception& e)
  {
    if (level)
      *level = keptLevel;
    this->Seed = keptSeed;
    vtkErrorMacro(<< this->GetClassName() << ": " << e.what());
    output->Initialize();
    return 0;
  }
  if (level)
    *level = keptLevel;
  this->Seed = keptSeed;
  return 1;
}
