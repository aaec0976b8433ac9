// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkGeodesicStrips
 * @brief Iso-geodesic strips: N strips of equal geodesic width between a
 * robust dmin and dmax. Adds the point array StripId (-1 outside).
 *
 * Reads the point array GeodesicDistance (vtkFastMarchingGeodesic). dmin
 * and dmax are the distances below which the fractions Trim and 1 - Trim of
 * the surface area lie (area-weighted quantiles: the few vertices nearest
 * the source and at the far extremity are ignored, and resampling the
 * surface hardly moves them). Field data GeodesicStripRange holds dmin, dmax.
 */
#pragma once

#include "MeshMarkGeodesicModule.h"
#include "vtkPolyDataAlgorithm.h"

class MESHMARKGEODESIC_EXPORT vtkGeodesicStrips : public vtkPolyDataAlgorithm
{
public:
  static vtkGeodesicStrips* New();
  vtkTypeMacro(vtkGeodesicStrips, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Number of strips (one per bit). Default: 64.
  vtkSetMacro(NumberOfStrips, int);
  vtkGetMacro(NumberOfStrips, int);
  /// Fraction of the surface area ignored at each end. Default: 0.01.
  vtkSetMacro(Trim, double);
  vtkGetMacro(Trim, double);

protected:
  vtkGeodesicStrips();
  ~vtkGeodesicStrips() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkGeodesicStrips(const vtkGeodesicStrips&) = delete;
  void operator=(const vtkGeodesicStrips&) = delete;
  int NumberOfStrips = 64;
  double Trim = 0.01;
};
