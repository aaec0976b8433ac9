// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkChoEmbed
 * @brief Embeds a watermark in the vertex-norm histogram (Cho, Prost & Jung
 * 2007): method I (Variant = Mean) or method II (Variant = Variance).
 *
 * Strength is the paper's alpha (default 0.02 when left at 0). Bins are
 * assigned to bits by a key-driven permutation. AreaWeighted uses the
 * surface centre of mass and area-weighted bin statistics, which resampling
 * (simplification, remeshing) moves less than the per-vertex ones.
 */
#pragma once

#include "MeshMarkChoModule.h"
#include "vtkMeshMarkEmbedFilter.h"

class MESHMARKCHO_EXPORT vtkChoEmbed : public vtkMeshMarkEmbedFilter
{
public:
  static vtkChoEmbed* New();
  vtkTypeMacro(vtkChoEmbed, vtkMeshMarkEmbedFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum
  {
    MEAN = 0,
    VARIANCE = 1
  };
  /// Method I (MEAN, default) or method II (VARIANCE).
  /// (The strength follows the variant's default unless it was set.)
  void SetVariant(int variant);
  vtkGetMacro(Variant, int);

  /// Surface centre and area-weighted statistics. Default: off (the paper).
  vtkSetMacro(AreaWeighted, bool);
  vtkGetMacro(AreaWeighted, bool);
  vtkBooleanMacro(AreaWeighted, bool);

  /// Re-embedding passes while the centre drifts. Default: 4.
  vtkSetMacro(MaxPasses, int);
  vtkGetMacro(MaxPasses, int);

  const char* GetMethodName() override;

protected:
  bool CheckProperties() override;
  vtkChoEmbed();
  ~vtkChoEmbed() override;
  EmbedOutput EmbedBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    const std::vector<unsigned char>& bits) override;

private:
  vtkChoEmbed(const vtkChoEmbed&) = delete;
  void operator=(const vtkChoEmbed&) = delete;
  int Variant = MEAN;
  bool AreaWeighted = false;
  int MaxPasses = 4;
};
