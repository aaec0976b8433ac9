// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkGeodesicEmbed
 * @brief Embeds a watermark in the histograms of geodesic distances (Luo &
 * Bors 2011): ProMean (Variant = MEAN, strip mean vs 1/2) or ProVar
 * (VARIANCE, strip second moment vs 1/3), or ROBUST ("geodesic-robust",
 * MeshMark's own): ProVar's embedding at a strength that uses the
 * distortion budget (0.7 by default), for a reading whose source is
 * refined (vtkGeodesicExtract).
 *
 * Moment frame and key-driven source as vtkGeodesicSource, fast marching,
 * strips as vtkGeodesicStrips, then the vertex placement scheme (see
 * geodesic_watermark.h): vertices slide over the surface along the front,
 * in front order. Then a blind check on the result (its own frame and
 * source); strips short of their bit are pushed harder in another pass.
 * Strength is alpha (default 0.1 for ProMean, 0.2 for ProVar). The output keeps the input's pose
 * and arrays; the --inspect port adds StripId, GeodesicDistance, Displacement.
 */
#pragma once

#include "MeshMarkGeodesicModule.h"
#include "vtkMeshMarkEmbedFilter.h"

class MESHMARKGEODESIC_EXPORT vtkGeodesicEmbed : public vtkMeshMarkEmbedFilter
{
public:
  static vtkGeodesicEmbed* New();
  vtkTypeMacro(vtkGeodesicEmbed, vtkMeshMarkEmbedFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum
  {
    MEAN = 0,
    VARIANCE = 1,
    ROBUST = 2
  };
  /// (The strength follows the variant's default unless it was set.)
  void SetVariant(int variant);
  vtkGetMacro(Variant, int);
  /// Fraction of the surface area ignored at each end of the distance range (area-weighted
  /// quantiles). Default: 0.01.
  vtkSetMacro(Trim, double);
  vtkGetMacro(Trim, double);
  /// Embed-and-verify passes. Default: 4.
  vtkSetMacro(MaxPasses, int);
  vtkGetMacro(MaxPasses, int);
  /// Moment domain (as vtkMomentAlignment): 0 volume (default), 1 surface.
  vtkSetMacro(Domain, int);
  vtkGetMacro(Domain, int);

  /// Strips of equal area (boundaries at area quantiles of the distance)
  /// instead of the paper's equal geodesic width; must match at
  /// extraction. Default: off.
  vtkSetMacro(EqualAreaStrips, bool);
  vtkGetMacro(EqualAreaStrips, bool);
  vtkBooleanMacro(EqualAreaStrips, bool);

  const char* GetMethodName() override;

protected:
  bool CheckProperties() override;
  vtkGeodesicEmbed();
  ~vtkGeodesicEmbed() override;
  EmbedOutput EmbedBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    const std::vector<unsigned char>& bits) override;

private:
  vtkGeodesicEmbed(const vtkGeodesicEmbed&) = delete;
  void operator=(const vtkGeodesicEmbed&) = delete;
  int Variant = MEAN;
  double Trim = 0.01;
  int MaxPasses = 4;
  int Domain = 0;
  bool EqualAreaStrips = false;
};
