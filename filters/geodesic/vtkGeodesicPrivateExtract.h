// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkGeodesicPrivateExtract
 * @brief Reads a geodesic-private mark with the owner's record and the key.
 *
 * The record is read and authenticated; the suspect is registered to the
 * original's pose (registration.h, as vtkNormalBinsExtract does), each
 * recorded source still on its surface (within MaxSourceOffsetPercent of
 * the diagonal) is marched from, every vertex goes to its nearest source,
 * and each region's strips are read between their recorded bounds; the
 * soft value of a bit is the mean over the regions that read it. Output:
 * the input with StripId and GeodesicRegion.
 */
#pragma once

#include "MeshMarkGeodesicModule.h"
#include "vtkMeshMarkPrivateExtractFilter.h"

#include <array>
#include <string>

class MESHMARKGEODESIC_EXPORT vtkGeodesicPrivateExtract : public vtkMeshMarkPrivateExtractFilter
{
public:
  static vtkGeodesicPrivateExtract* New();
  vtkTypeMacro(vtkGeodesicPrivateExtract, vtkMeshMarkPrivateExtractFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// A recorded source farther than this from the registered suspect's
  /// surface (in % of the diagonal) was cropped away. Default: 1.
  vtkSetMacro(MaxSourceOffsetPercent, double);
  vtkGetMacro(MaxSourceOffsetPercent, double);
  /// Readings the compass search of each source may add (0: read from the
  /// recorded source's closest point). Default: 0 (on bunny00 after noise
  /// 0.5 %, remeshing, crop 50 % and smoothing 30 it changed no BER but one,
  /// for the worse, at three times the time).
  vtkSetMacro(SourceSearch, int);
  vtkGetMacro(SourceSearch, int);
  /// Results of the last run (the registration: the base class's): the
  /// regions read.
  int GetRegionsRead() const { return this->RegionsRead; }
#ifndef __VTK_WRAP__
  std::vector<ExtraResult> GetExtraResults() const override;
#endif

  const char* GetMethodName() override
  {
    return "geodesic-private";
  }

protected:
  bool CheckProperties() override;
  vtkGeodesicPrivateExtract();
  ~vtkGeodesicPrivateExtract() override;
  ExtractOutput ExtractBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    std::size_t nbits) override;

private:
  vtkGeodesicPrivateExtract(const vtkGeodesicPrivateExtract&) = delete;
  void operator=(const vtkGeodesicPrivateExtract&) = delete;
  double MaxSourceOffsetPercent = 1;
  int SourceSearch = 0;
  int RegionsRead = 0;
};
