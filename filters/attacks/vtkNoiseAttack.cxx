// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkNoiseAttack.h"

#include "attack_noise.h"

#include "MeshMarkPolyDataAccess.h"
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
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<double> xyz = meshmark::PointsOf(input);
  meshmark::AddNoise(xyz.data(),
    static_cast<std::size_t>(n),
    this->Amplitude,
    this->Distribution == 0 ? meshmark::NoiseDistribution::Uniform
                            : meshmark::NoiseDistribution::Gaussian,
    this->Seed);
  meshmark::CopyWithPoints(input, xyz, output);
  return 1;
}
