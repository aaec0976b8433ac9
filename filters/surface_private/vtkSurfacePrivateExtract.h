// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkSurfacePrivateExtract
 * @brief Reads a surface-private mark with the owner's record and the key.
 *
 * The record is read and authenticated; the suspect is registered to the
 * original's pose (registration.h); the line through each recorded sample
 * of the original, along its normal, meets the suspect's surface (within
 * MaxOffsetPercent of the diagonal); each patch's crossings give its bump
 * by least squares, and a bit's soft value is the weighted mean over its
 * patches read (surface_private.h). Output: the input with SurfacePatch
 * and the registration as field data.
 */
#pragma once

#include "MeshMarkSurfacePrivateModule.h"
#include "vtkMeshMarkPrivateExtractFilter.h"

#include <array>
#include <string>

class MESHMARKSURFACEPRIVATE_EXPORT vtkSurfacePrivateExtract
  : public vtkMeshMarkPrivateExtractFilter
{
public:
  static vtkSurfacePrivateExtract* New();
  vtkTypeMacro(vtkSurfacePrivateExtract, vtkMeshMarkPrivateExtractFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The farthest crossing of a sample's line with the suspect that is
  /// taken (% of the diagonal). Default: 1.
  vtkSetMacro(MaxOffsetPercent, double);
  vtkGetMacro(MaxOffsetPercent, double);
  /// Results of the last run (the registration: the base class's): the
  /// samples met and the patches read.
  int GetPatchesRead() const { return this->PatchesRead; }
  double GetSamplesMet() const { return this->SamplesMet; }
#ifndef __VTK_WRAP__
  std::vector<ExtraResult> GetExtraResults() const override;
#endif

  const char* GetMethodName() override
  {
    return "surface-private";
  }

protected:
  bool CheckProperties() override;
  vtkSurfacePrivateExtract();
  ~vtkSurfacePrivateExtract() override;

  ExtractOutput ExtractBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    std::size_t nbits) override;

private:
  vtkSurfacePrivateExtract(const vtkSurfacePrivateExtract&) = delete;
  void operator=(const vtkSurfacePrivateExtract&) = delete;
  double MaxOffsetPercent = 1;
  int PatchesRead = 0;
  double SamplesMet = 0;
};
