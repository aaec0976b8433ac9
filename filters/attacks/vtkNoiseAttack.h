// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkNoiseAttack
 * @brief Benchmark noise: each coordinate += U[-A d, A d] (Uniform) or
 * N(0, (A d)^2) (Gaussian); d = mean vertex distance to the vertex centroid,
 * A = Amplitude in percent.
 */
#pragma once

#include "MeshMarkAttacksModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <string>

class MESHMARKATTACKS_EXPORT vtkNoiseAttack : public vtkPolyDataAlgorithm
{
public:
  static vtkNoiseAttack* New();
  vtkTypeMacro(vtkNoiseAttack, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Amplitude A in percent of d. Default: 0.1.
  vtkSetMacro(Amplitude, double);
  vtkGetMacro(Amplitude, double);

  /// 0 = uniform (default), 1 = Gaussian.
  vtkSetMacro(Distribution, int);
  vtkGetMacro(Distribution, int);

  /// Seed of the noise. Default: 0.
  vtkSetMacro(Seed, vtkIdType);
  vtkGetMacro(Seed, vtkIdType);

  /// Amplitudes as a time series: "0.05 0.10 0.30 0.50" gives one time
  /// step per amplitude (step k: the k-th, overriding Amplitude), so that
  /// ParaView's time controls scrub through them. Default: empty (none).
  vtkSetStdStringFromCharMacro(LevelSeries);
  vtkGetCharFromStdStringMacro(LevelSeries);
  /// The seeds of those steps, one per level (empty: Seed for all).
  vtkSetStdStringFromCharMacro(SeedSeries);
  vtkGetCharFromStdStringMacro(SeedSeries);

protected:
  vtkNoiseAttack() = default;
  ~vtkNoiseAttack() override = default;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkNoiseAttack(const vtkNoiseAttack&) = delete;
  void operator=(const vtkNoiseAttack&) = delete;
  double Amplitude = 0.1;
  int Distribution = 0;
  vtkIdType Seed = 0;
  std::string LevelSeries, SeedSeries;
};
