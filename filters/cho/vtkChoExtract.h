// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkChoExtract
 * @brief Blind extraction of a vtkChoEmbed watermark: needs the key, N, the
 * variant and the AreaWeighted choice used at embedding.
 */
#pragma once

#include "MeshMarkChoModule.h"
#include "vtkMeshMarkExtractFilter.h"

class MESHMARKCHO_EXPORT vtkChoExtract : public vtkMeshMarkExtractFilter
{
public:
  static vtkChoExtract* New();
  vtkTypeMacro(vtkChoExtract, vtkMeshMarkExtractFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// 0 = method I (mean, default), 1 = method II (variance).
  /// (The strength follows the variant's default unless it was set.)
  void SetVariant(int variant);
  vtkGetMacro(Variant, int);

  /// As at embedding. Default: off.
  vtkSetMacro(AreaWeighted, bool);
  vtkGetMacro(AreaWeighted, bool);
  vtkBooleanMacro(AreaWeighted, bool);

  const char* GetMethodName() override;

protected:
  vtkChoExtract();
  ~vtkChoExtract() override;
  ExtractOutput ExtractBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    std::size_t nbits) override;

private:
  vtkChoExtract(const vtkChoExtract&) = delete;
  void operator=(const vtkChoExtract&) = delete;
  int Variant = 0;
  bool AreaWeighted = false;
};
