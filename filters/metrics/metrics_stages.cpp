// SPDX-License-Identifier: GPL-3.0-or-later
// The metrics stages: distances of a distorted mesh to its reference, each
// parameter bound to its property
// (pipelines/stage_bindings.h; compiled into the pipelines library).
#include "stage_bindings.h"

#include "metrics_params.h"

#include "vtkMSDM2.h"
#include "vtkSurfaceDistance.h"

namespace meshmark::detail::stage_folders
{
void metrics(StageFolder& folder)
{
  // Comparison metrics: two inputs.
  {
    auto d = Stage("surface-distance",
      "vtkSurfaceDistance",
      "Surface Distance",
      "Metro-style MRMS and Hausdorff distance of the distorted mesh (input 1) to the reference "
      "(input 0), in % of the reference's diagonal (point array SurfaceDistance)",
      metrics_params::SurfaceDistance());
    d.inputs = { Port("Reference", "the reference (original) mesh"),
      Port("Distorted", "the distorted (e.g. watermarked) mesh") };
    folder.Add(d,
      Factory<vtkSurfaceDistance>(),
      { MM_BIND(vtkSurfaceDistance, NumberOfSamples), MM_BIND(vtkSurfaceDistance, Seed) });
  }
  {
    auto d = Stage("msdm2",
      "vtkMSDM2",
      "MSDM2",
      "perceptual distance MSDM2 (Lavoue 2011) of the distorted mesh (input 1) to the reference "
      "(input 0)",
      metrics_params::MSDM2());
    d.inputs = { Port("Reference", "the reference (original) mesh"),
      Port("Distorted", "the distorted (e.g. watermarked) mesh") };
    folder.Add(d, Factory<vtkMSDM2>(), { MM_BIND(vtkMSDM2, StabilisingConstant) });
  }
}
} // namespace meshmark::detail::stage_folders
