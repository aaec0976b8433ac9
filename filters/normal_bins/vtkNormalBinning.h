// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkNormalBinning
 * @brief Bins of face normals (Benedens 1999, E2): cell array BinId, and
 * on output port 1 the orientation histogram (the paper's Figure 1).
 *
 * Bin centres: a subdivided icosahedron (Centres = ICOSAHEDRON, Level
 * 0, 1, 2 ... for 12, 42, 162 ... bins), NumberOfBins centres spread evenly
 * (SPREAD, the paper's 16, 32, 100), or NumberOfBins centres drawn from
 * the key (KEY). Each bin's radius is RadiusDegrees, capped at half the
 * angle to its nearest neighbour so that bins never overlap. The input's
 * faces must be consistently oriented (vtkNormalConsistency first).
 *
 * Port 0: the input with cell array BinId (the candidate bin of each face,
 * -1 when its normal falls in none) and field data BinCentres, BinRadii.
 * Port 1: one vertex per bin centre with point vectors BinArea (the centre
 * times the area of the bin's faces) and scalars BinSelectedOrder (the
 * bit the bin carries when SelectedBins > 0 and a key is set, else -1:
 * the bins vtkNormalBinsEmbed marks, by the same eligibility, see
 * normal_bins_watermark.h) and BinEligible.
 */
#pragma once

#include "MeshMarkNormalBinsModule.h"
#include "vtkMeshMarkKeyedAlgorithm.h"

#include <string>

class MESHMARKNORMALBINS_EXPORT vtkNormalBinning : public vtkMeshMarkKeyedAlgorithm
{
public:
  static vtkNormalBinning* New();
  vtkTypeMacro(vtkNormalBinning, vtkMeshMarkKeyedAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum
  {
    ICOSAHEDRON = 0,
    SPREAD = 1,
    KEY = 2
  };
  /// Bin centres. Default: SPREAD.
  vtkSetMacro(Centres, int);
  vtkGetMacro(Centres, int);
  /// Icosahedron subdivisions (ICOSAHEDRON). Default: 2 (162 bins).
  /// The defaults are vtkNormalBinsEmbed's, so the two show the same bins.
  vtkSetMacro(Level, int);
  vtkGetMacro(Level, int);
  /// Number of candidate bins (SPREAD, KEY). Default: 100.
  vtkSetMacro(NumberOfBins, int);
  vtkGetMacro(NumberOfBins, int);
  /// Requested bin radius in degrees. Default: 10.
  vtkSetMacro(RadiusDegrees, double);
  vtkGetMacro(RadiusDegrees, double);
  /// Bins chosen by the key to carry bits (0: none marked). Default: 0.
  vtkSetMacro(SelectedBins, int);
  vtkGetMacro(SelectedBins, int);
  /// Only bins likely to survive are eligible (as vtkNormalBinsEmbed's
  /// PreferStableBins). Default: off.
  vtkSetMacro(PreferStableBins, bool);
  vtkGetMacro(PreferStableBins, bool);
  vtkBooleanMacro(PreferStableBins, bool);

protected:
  vtkNormalBinning();
  ~vtkNormalBinning() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkNormalBinning(const vtkNormalBinning&) = delete;
  void operator=(const vtkNormalBinning&) = delete;
  int Centres = SPREAD;
  int Level = 2;
  int NumberOfBins = 100;
  double RadiusDegrees = 10;
  int SelectedBins = 0;
  bool PreferStableBins = false;
};
