// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkSurfacePrivateEmbed
 * @brief surface-private (MeshMark's own, after Praun, Hoppe & Finkelstein
 * 1999): key-signed smooth bumps of the surface along its normals, R
 * patches per bit, and the owner's record of the original's samples.
 *
 * The patches are the nearest-centre cells of R N centres spread by
 * farthest-point sampling; each vertex moves along its normal by the
 * strength (% of the bounding-box diagonal) times the bit's sign, the
 * patch's key sign and a weight rising smoothly from the patch border
 * (surface_private.h). The record (authenticated, never the key) keeps
 * the centres, the registration reference and samples of the original
 * surface with their normals. It is kept as text (GetRecordText) and,
 * when RecordFile is set, written atomically.
 */
#pragma once

#include "MeshMarkSurfacePrivateModule.h"
#include "vtkMeshMarkPrivateEmbedFilter.h"

#include <string>

class MESHMARKSURFACEPRIVATE_EXPORT vtkSurfacePrivateEmbed : public vtkMeshMarkPrivateEmbedFilter
{
public:
  static vtkSurfacePrivateEmbed* New();
  vtkTypeMacro(vtkSurfacePrivateEmbed, vtkMeshMarkPrivateEmbedFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Patches per bit (fewer on a small mesh: 32 vertices or more per
  /// patch). Default: 3.
  vtkSetMacro(Replicas, int);
  vtkGetMacro(Replicas, int);
  /// Samples of the original kept per patch in the record (at most).
  /// Default: 256.
  vtkSetMacro(Samples, int);
  vtkGetMacro(Samples, int);

  const char* GetMethodName() override { return "surface-private"; }

protected:
  bool CheckProperties() override;
  vtkSurfacePrivateEmbed();
  ~vtkSurfacePrivateEmbed() override;
  EmbedOutput EmbedBits(const std::vector<double>& xyz,
    const std::vector<std::int64_t>& tri,
    const std::vector<unsigned char>& bits) override;

private:
  vtkSurfacePrivateEmbed(const vtkSurfacePrivateEmbed&) = delete;
  void operator=(const vtkSurfacePrivateEmbed&) = delete;
  int Replicas = 3;
  int Samples = 256;
};
