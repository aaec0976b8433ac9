// SPDX-License-Identifier: GPL-3.0-or-later
// The geodesic stages' filter classes and their properties, each bound to the
// parameter the method's description names (pipelines/stage_bindings.h;
// compiled into the pipelines library).
#include "stage_bindings.h"

#include "vtkGeodesicEmbed.h"
#include "vtkGeodesicExtract.h"
#include "vtkGeodesicPrivateEmbed.h"
#include "vtkGeodesicPrivateExtract.h"

namespace meshmark::detail::method_stages
{
void geodesic(MethodClasses& classes)
{
  classes["vtkGeodesicEmbed"] = Method<vtkGeodesicEmbed>(With(EmbedCommon(),
    { MM_BIND(vtkGeodesicEmbed, Trim),
      MM_BIND(vtkGeodesicEmbed, EqualAreaStrips),
      MM_BIND(vtkGeodesicEmbed, MaxPasses) }));
  classes["vtkGeodesicExtract"] = Method<vtkGeodesicExtract>(With(ExtractCommon(),
    { MM_BIND(vtkGeodesicExtract, Trim),
      MM_BIND(vtkGeodesicExtract, EqualAreaStrips),
      MM_BIND(vtkGeodesicExtract, SignMargin),
      MM_BIND(vtkGeodesicExtract, SourceSearch) }));
  classes["vtkGeodesicPrivateEmbed"] = Method<vtkGeodesicPrivateEmbed>(With(EmbedCommon(),
    { MM_BIND(vtkGeodesicPrivateEmbed, RecordFile),
      MM_BIND(vtkGeodesicPrivateEmbed, Regions),
      MM_BIND(vtkGeodesicPrivateEmbed, Trim),
      MM_BIND(vtkGeodesicPrivateEmbed, MaxPasses) }));
  classes["vtkGeodesicPrivateExtract"] = Method<vtkGeodesicPrivateExtract>(With(ExtractCommon(),
    { MM_BIND(vtkGeodesicPrivateExtract, RecordFile),
      MM_BIND(vtkGeodesicPrivateExtract, MaxSourceOffsetPercent),
      MM_BIND(vtkGeodesicPrivateExtract, SourceSearch) }));
}
} // namespace meshmark::detail::method_stages
