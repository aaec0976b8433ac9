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
#include "vtkPolyDataAlgorithm.h"

#include <string>

class MESHMARKGEODESIC_EXPORT vtkGeodesicSource : public vtkPolyDataAlgorithm
{
public:
  static vtkGeodesicSource* New();
  vtkTypeMacro(vtkGeodesicSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The secret key: a key file whose bytes are the key (one trailing
  /// newline stripped, as the command reads --key-file; read when the stage
  /// runs, so that a state file saves only its name), else the bytes set
  /// (SetKeyBytes, from C++), else MESHMARK_KEY. Default: none.
  vtkSetStdStringFromCharMacro(KeyFile);
  vtkGetCharFromStdStringMacro(KeyFile);
  /// The key as text (kept for scripts; prefer KeyFile, a text key would be
  /// saved in a state file).
  void SetKeyText(const char* key);
#ifndef __VTK_WRAP__
  /// The key as raw bytes (may hold any byte).
  void SetKeyBytes(const std::string& key);
#endif

  /// As vtkMomentAlignment's Domain: 0 volume (default), 1 surface.
  vtkSetClampMacro(Domain, int, 0, 1);
  vtkGetMacro(Domain, int);

protected:
  vtkGeodesicSource();
  ~vtkGeodesicSource() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkGeodesicSource(const vtkGeodesicSource&) = delete;
  void operator=(const vtkGeodesicSource&) = delete;
  std::string KeyBytes, KeyFile;
  std::string Key; // resolved when the stage runs
  int Domain = 0;
};
