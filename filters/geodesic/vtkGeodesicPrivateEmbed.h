// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkGeodesicPrivateEmbed
 * @brief geodesic-private (MeshMark's own): ProVar's strips in K regions of
 * the surface, each carrying the whole payload, and the owner's record.
 *
 * The regions are the geodesic Voronoi cells of K sources spread along the
 * first principal axis (geodesic_private.h); each region is embedded as
 * ProVar, from its own source, moving its own vertices only. The record
 * (authenticated, never the key) keeps the sources, each region's strip
 * range and the registration reference, so that the reading can find the
 * regions again on a cropped or re-posed copy. It is kept as text
 * (GetRecordText) and, when RecordFile is set, written atomically.
 */
#pragma once

#include "MeshMarkGeodesicModule.h"
#include "vtkMeshMarkPrivateEmbedFilter.h"

#include <string>

class MESHMARKGEODESIC_EXPORT vtkGeodesicPrivateEmbed : public vtkMeshMarkPrivateEmbedFilter
{
public:
  static vtkGeodesicPrivateEmbed* New();
  vtkTypeMacro(vtkGeodesicPrivateEmbed, vtkMeshMarkPrivateEmbedFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Regions K, each with its own source and the whole payload. Default: 2.
  vtkSetMacro(Regions, int);
  vtkGetMacro(Regions, int);
  /// Fraction of the area ignored at each end of a region's range. Default: 0.01.
  vtkSetMacro(Trim, double);
  vtkGetMacro(Trim, double);
  /// Embed-and-verify passes per region. Default: 4.
  vtkSetMacro(MaxPasses, int);
  vtkGetMacro(MaxPasses, int);

  const char* GetMethodName() override { return "geodesic-private"; }

protected:
  bool CheckProperties() override;
  vtkGeodesicPrivateEmbed();
  ~vtkGeodesicPrivateEmbed() override;
  EmbedOutput EmbedBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    const std::vector<unsigned char>& bits) override;

private:
  vtkGeodesicPrivateEmbed(const vtkGeodesicPrivateEmbed&) = delete;
  void operator=(const vtkGeodesicPrivateEmbed&) = delete;
  int Regions = 2;
  double Trim = 0.01;
  int MaxPasses = 4;
};
