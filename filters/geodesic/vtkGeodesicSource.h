// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkGeodesicSource
 * @brief The key-driven source point of the geodesic watermark.
 *
 * A direction drawn from the key in the mesh's moment frame; the line
 * through the centre of mass along it, in both directions, meets the
 * surface (through a VTK cell locator); the intersection farthest from the
 * centre is the source; a new direction is drawn when the line misses.
 * Output: one vertex at the source, with field data GeodesicSourceFace (the
 * triangle holding it), GeodesicSourcePoint and GeodesicSourceAttempts.
 * The input mesh is in any pose: the frame is computed here.
 */
#pragma once

#include "MeshMarkGeodesicModule.h"
#include "vtkMeshMarkKeyedAlgorithm.h"

#include <string>

class MESHMARKGEODESIC_EXPORT vtkGeodesicSource : public vtkMeshMarkKeyedAlgorithm
{
public:
  static vtkGeodesicSource* New();
  vtkTypeMacro(vtkGeodesicSource, vtkMeshMarkKeyedAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// As vtkMomentAlignment's Domain: 0 volume (default), 1 surface.
  vtkSetMacro(Domain, int);
  vtkGetMacro(Domain, int);

protected:
  vtkGeodesicSource();
  ~vtkGeodesicSource() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkGeodesicSource(const vtkGeodesicSource&) = delete;
  void operator=(const vtkGeodesicSource&) = delete;
  int Domain = 0;
};
