// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkNoiseAttack.h"

#include "attacks_params.h"
#include "domain_check.h"

#include "attacks/attack_noise.h"

#include "level_series.h"
#include "polydata_access.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

vtkStandardNewMacro(vtkNoiseAttack);

void vtkNoiseAttack::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Amplitude: " << this->Amplitude << " %\n";
  os << indent << "Distribution: " << (this->Distribution == 0 ? "uniform" : "gaussian") << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "LevelSeries: " << this->LevelSeries << "\n";
  os << indent << "SeedSeries: " << this->SeedSeries << "\n";
}

int vtkNoiseAttack::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outVec)
{
  try
  {
    const auto s = meshmark::ParseLevelSeries(this->LevelSeries, this->SeedSeries);
    meshmark::AdvertiseLevelSteps(outVec->GetInformationObject(0), s.levels);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "level series: " << e.what());
    return 0;
  }
  return 1;
}

int vtkNoiseAttack::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkNoiseAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  output->ShallowCopy(input);
  if (!input->GetPoints())
    return 1;
  double amplitude = this->Amplitude;
  vtkIdType seed = this->Seed;
  std::string context;
  meshmark::LevelSeries s;
  std::size_t k = 0;
  try
  {
    s = meshmark::ParseLevelSeries(this->LevelSeries, this->SeedSeries);
    if (!s.levels.empty())
    {
      k = meshmark::RequestedLevel(outVec->GetInformationObject(0), s.levels);
      amplitude = s.levels[k];
      if (!s.seeds.empty())
        seed = s.seeds[k];
      context = "time step " + std::to_string(k) + " of the level series";
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "level series: " << e.what());
    output->Initialize();
    return 0;
  }
  if (!meshmark::CheckDomains(this,
        meshmark::attack_params::Noise(),
        { { "Amplitude", amplitude },
          { "Distribution", static_cast<double>(this->Distribution) },
          { "Seed", static_cast<double>(seed) } },
        context))
  {
    output->Initialize();
    return 0;
  }
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<double> xyz = meshmark::PointsOf(input);
  meshmark::AddNoise(xyz.data(),
    static_cast<std::size_t>(n),
    amplitude,
    this->Distribution == 0 ? meshmark::NoiseDistribution::Uniform
                            : meshmark::NoiseDistribution::Gaussian,
    seed);
  meshmark::CopyWithPoints(input, xyz, output);
  if (!s.levels.empty())
    meshmark::MarkLevel(output, s, k, seed);
  return 1;
}
