// SPDX-License-Identifier: GPL-3.0-or-later
// The surface_private stages' filter classes and their properties, each bound to the
// parameter the method's description names (pipelines/stage_bindings.h;
// compiled into the pipelines library).
#include "stage_bindings.h"

#include "vtkSurfacePrivateEmbed.h"
#include "vtkSurfacePrivateExtract.h"

namespace meshmark::detail::stage_folders
{
void surface_private(StageFolder& folder)
{
  folder.classes["vtkSurfacePrivateEmbed"] = Method<vtkSurfacePrivateEmbed>(With(EmbedCommon(),
    { MM_BIND(vtkSurfacePrivateEmbed, RecordFile),
      MM_BIND(vtkSurfacePrivateEmbed, Replicas),
      MM_BIND(vtkSurfacePrivateEmbed, Samples) }));
  folder.classes["vtkSurfacePrivateExtract"] =
    Method<vtkSurfacePrivateExtract>(With(ExtractCommon(),
      { MM_BIND(vtkSurfacePrivateExtract, RecordFile),
        MM_BIND(vtkSurfacePrivateExtract, MaxOffsetPercent) }));
}
} // namespace meshmark::detail::stage_folders
