// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkNormalBinsEmbed
 * @brief Embeds a private watermark in the distribution of face normals
 * (Benedens 1999, E1-E3) and writes the owner's record.
 *
 * E1: faces oriented by connectivity (outward). E2: candidate bins as
 * vtkNormalBinning (Centres, Level, NumberOfBins, RadiusDegrees); the key
 * chooses which eligible bins carry the N bits (PreferStableBins keeps only
 * bins with enough faces, content away from the border and low roughness;
 * AvoidRecordFile keeps away from another mark's bins). E3: per-vertex
 * derivative-free search (nlopt) of the paper's cost, see
 * normal_bins_watermark.h. Strength is Delta_max (default 0.3, the paper's);
 * alpha, beta and the search range do not scale with it.
 *
 * The record (normal_bins_record.h) is kept as text (GetRecordText) and,
 * when RecordFile is set, written atomically to that file. It holds every
 * candidate bin and the registration reference, never the key.
 */
#pragma once

#include "MeshMarkNormalBinsModule.h"
#include "vtkMeshMarkPrivateEmbedFilter.h"

#include <string>

class MESHMARKNORMALBINS_EXPORT vtkNormalBinsEmbed : public vtkMeshMarkPrivateEmbedFilter
{
public:
  static vtkNormalBinsEmbed* New();
  vtkTypeMacro(vtkNormalBinsEmbed, vtkMeshMarkPrivateEmbedFilter);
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
  vtkSetMacro(Level, int);
  vtkGetMacro(Level, int);
  /// Candidate bins (SPREAD, KEY). Default: 100.
  vtkSetMacro(NumberOfBins, int);
  vtkGetMacro(NumberOfBins, int);
  /// Requested bin radius, degrees (capped for non-overlap). Default: 10.
  vtkSetMacro(RadiusDegrees, double);
  vtkGetMacro(RadiusDegrees, double);

  /// Largest turn of a normal outside / inside the marked bins (degrees).
  /// Defaults: 5 and 10 (the paper's alpha and beta).
  vtkSetMacro(AlphaDegrees, double);
  vtkGetMacro(AlphaDegrees, double);
  vtkSetMacro(BetaDegrees, double);
  vtkGetMacro(BetaDegrees, double);
  /// Weight w1 of the radius term (w2 = 1 - w1). Default: 0.4.
  vtkSetMacro(W1, double);
  vtkGetMacro(W1, double);
  /// Passes over the vertices and searches per vertex. Defaults: 3 and 2.
  vtkSetMacro(Iterations, int);
  vtkGetMacro(Iterations, int);
  vtkSetMacro(Refinements, int);
  vtkGetMacro(Refinements, int);
  /// Search range delta in mean edge lengths. Default: 0.1.
  vtkSetMacro(SearchRange, double);
  vtkGetMacro(SearchRange, double);
  /// Halve delta after each pass (the text's "reduce delta"). Default: off
  /// (its experiments kept delta constant).
  vtkSetMacro(ReduceRange, bool);
  vtkGetMacro(ReduceRange, bool);
  vtkBooleanMacro(ReduceRange, bool);
  /// nlopt algorithm: neldermead (default), sbplx, cobyla, bobyqa, praxis.
  vtkSetStdStringFromCharMacro(Optimiser);
  vtkGetCharFromStdStringMacro(Optimiser);
  /// Cost evaluations per search. Default: 40.
  vtkSetMacro(MaxEvaluations, int);
  vtkGetMacro(MaxEvaluations, int);
  /// Mean of the face costs instead of the maximum. Default: off.
  vtkSetMacro(MeanCost, bool);
  vtkGetMacro(MeanCost, bool);
  vtkBooleanMacro(MeanCost, bool);
  /// Area-weighted centres of mass (the paper's improvement). Default: off.
  vtkSetMacro(AreaWeighted, bool);
  vtkGetMacro(AreaWeighted, bool);
  vtkBooleanMacro(AreaWeighted, bool);
  /// Turn each bin's frame so the centre of mass lies on the y axis: equal
  /// 0 and 1 regions. Default: off.
  vtkSetMacro(EqualRegions, bool);
  vtkGetMacro(EqualRegions, bool);
  vtkBooleanMacro(EqualRegions, bool);
  /// Only bins likely to survive carry bits. Default: off.
  vtkSetMacro(PreferStableBins, bool);
  vtkGetMacro(PreferStableBins, bool);
  vtkBooleanMacro(PreferStableBins, bool);
  /// Another mark's record: bins overlapping its candidate bins are not
  /// used. Default: none.
  vtkSetStdStringFromCharMacro(AvoidRecordFile);
  vtkGetCharFromStdStringMacro(AvoidRecordFile);

  const char* GetMethodName() override;

protected:
  bool CheckProperties() override;
  vtkNormalBinsEmbed();
  ~vtkNormalBinsEmbed() override;
  EmbedOutput EmbedBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    const std::vector<unsigned char>& bits) override;

private:
  vtkNormalBinsEmbed(const vtkNormalBinsEmbed&) = delete;
  void operator=(const vtkNormalBinsEmbed&) = delete;
  int Centres = SPREAD;
  int Level = 2;
  int NumberOfBins = 100;
  double RadiusDegrees = 10;
  double AlphaDegrees = 5;
  double BetaDegrees = 10;
  double W1 = 0.4;
  int Iterations = 3;
  int Refinements = 2;
  double SearchRange = 0.1;
  bool ReduceRange = false;
  std::string Optimiser = "neldermead";
  int MaxEvaluations = 40;
  bool MeanCost = false;
  bool AreaWeighted = false;
  bool EqualRegions = false;
  bool PreferStableBins = false;
  std::string AvoidRecordFile;
};
