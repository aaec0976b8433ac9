// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkAttack.h"

#include "attacks_params.h"
#include "domain_check.h"
#include "level_series.h"
#include "polydata_access.h"

#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <exception>
#include <stdexcept>

int vtkMeshMarkAttack::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outVec)
{
  try
  {
    const auto s = meshmark::ParseLevelSeries(this->LevelSeries, this->SeedSeries);
    if (!s.levels.empty() && !this->LevelMember())
      throw std::invalid_argument(std::string(this->GetClassName()) + " takes no level series");
    meshmark::AdvertiseLevelSteps(outVec->GetInformationObject(0), s.levels);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "level series: " << e.what());
    return 0;
  }
  return 1;
}

int vtkMeshMarkAttack::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkMeshMarkAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  output->Initialize();
  // A level series: this step's level (and seed) for this run only.
  double* level = this->LevelMember();
  const double keptLevel = level ? *level : 0;
  const vtkIdType keptSeed = this->Seed;
  bool ok = false;
  try
  {
    std::string context;
    const auto s = meshmark::ParseLevelSeries(this->LevelSeries, this->SeedSeries);
    std::size_t k = 0;
    const bool series = !s.levels.empty() && level;
    if (series)
    {
      k = meshmark::RequestedLevel(outVec->GetInformationObject(0), s.levels);
      *level = s.levels[k];
      if (!s.seeds.empty())
        this->Seed = s.seeds[k];
      context = "time step " + std::to_string(k) + " of the level series";
    }
    meshmark::TriMesh mesh;
    if (meshmark::CheckDomains(this,
          meshmark::attack_params::Common(),
          { { "Seed", static_cast<double>(this->Seed) } },
          context) &&
        this->CheckProperties(context) && meshmark::InputTriangles(this, input, mesh))
    {
      this->Attack(input, mesh, output);
      if (series)
        meshmark::MarkLevel(output, s, k, this->Seed);
      ok = true;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< this->GetClassName() << ": " << e.what());
  }
  if (level)
    *level = keptLevel;
  this->Seed = keptSeed;
  if (!ok)
    output->Initialize();
  return ok ? 1 : 0;
}
