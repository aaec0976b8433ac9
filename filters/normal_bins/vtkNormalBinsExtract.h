// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkNormalBinsExtract
 * @brief Reads a Benedens normal-bin mark (R1-R4) with the owner's record
 * and the key.
 *
 * The record is read and authenticated (a missing, truncated or edited
 * record, or another key, is an error). The suspect is registered to the
 * original's pose (registration.h: moment frames with sign and axis-order
 * hypotheses, then trimmed ICP onto its surface); when the registration
 * residual exceeds MaxResidual (a fraction of the original's diagonal) or
 * fewer than half the reference points find the surface, the mesh does not
 * match the record: an error. Then E1 orientation, the record's bins and
 * frames, the key's bins, and soft value (cx - cx_original) / Delta_max.
 * Output: the input (its pose) with cell arrays BinId and BitIndex.
 */
#pragma once

#include "MeshMarkNormalBinsModule.h"
#include "vtkMeshMarkPrivateExtractFilter.h"

#include <array>
#include <string>

class MESHMARKNORMALBINS_EXPORT vtkNormalBinsExtract : public vtkMeshMarkPrivateExtractFilter
{
public:
  static vtkNormalBinsExtract* New();
  vtkTypeMacro(vtkNormalBinsExtract, vtkMeshMarkPrivateExtractFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Largest registration residual (RMS distance, in % of the diagonal) of
  /// a matching mesh; 100 reads any copy, whatever share of the reference
  /// points lies on its surface. Default: 1.
  vtkSetMacro(MaxResidualPercent, double);
  vtkGetMacro(MaxResidualPercent, double);
  /// Smallest fraction of the reference points that must find the
  /// suspect's surface (within the trimming distance). Default: 0.5.
  vtkSetMacro(MinInliers, double);
  vtkGetMacro(MinInliers, double);
  /// Skip registration (the suspect is known to be in the original's pose).
  /// Default: off.
  vtkSetMacro(SkipRegistration, bool);
  vtkGetMacro(SkipRegistration, bool);
  vtkBooleanMacro(SkipRegistration, bool);

  const char* GetMethodName() override;

protected:
  bool CheckProperties() override;
  vtkNormalBinsExtract();
  ~vtkNormalBinsExtract() override;
  ExtractOutput ExtractBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    std::size_t nbits) override;

private:
  vtkNormalBinsExtract(const vtkNormalBinsExtract&) = delete;
  void operator=(const vtkNormalBinsExtract&) = delete;
  double MaxResidualPercent = 1;
  double MinInliers = 0.5;
  bool SkipRegistration = false;
};
