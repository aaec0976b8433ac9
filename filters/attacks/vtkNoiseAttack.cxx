// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkNoiseAttack.h"

#include "attacks/attack_noise.h"

#include "level_series.h"
#include "polydata_access.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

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
    meshmark::AdvertiseLevelSteps(outVec->GetInformationObject(0), s.levels.size());
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "level series: " << e.what());
    return 0;
  }
  return 1;
}

int vtkNoiseAttack::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkPolyData* input = vtkPolyData::GetData(inVec[0]);
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  output->ShallowCopy(input);
  if (!input->GetPoints())
    return 1;
  double amplitude = this->Amplitude;
  vtkIdType seed = this->Seed;
  try
  {
    const auto s = meshmark::ParseLevelSeries(this->LevelSeries, this->SeedSeries);
    if (!s.levels.empty())
    {
      const std::size_t k =
        meshmark::RequestedLevel(outVec->GetInformationObject(0), s.levels.size());
      amplitude = s.levels[k];
      if (!(amplitude >= 0 && amplitude <= 100))
        throw std::invalid_argument("an amplitude lies in [0, 100]");
      if (!s.seeds.empty())
        seed = s.seeds[k];
      output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), static_cast<double>(k));
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "level series: " << e.what());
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
  return 1;
}
