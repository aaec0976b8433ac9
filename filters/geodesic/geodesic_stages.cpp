// SPDX-License-Identifier: GPL-3.0-or-later
// The geodesic stages: the method classes, their properties each bound to the
// parameter the method's description names, and the stages of its steps
// (pipelines/stage_bindings.h; compiled into the pipelines library).
#include "stage_bindings.h"

#include "geodesic_params.h"

#include "description/method_description.h"
#include "vtkFastMarchingGeodesic.h"
#include "vtkGeodesicEmbed.h"
#include "vtkGeodesicExtract.h"
#include "vtkGeodesicPrivateEmbed.h"
#include "vtkGeodesicPrivateExtract.h"
#include "vtkGeodesicStrips.h"
#include "vtkMomentAlignment.h"

namespace meshmark::detail::stage_folders
{
void geodesic(StageFolder& folder)
{
  folder.classes["vtkGeodesicEmbed"] = Method<vtkGeodesicEmbed>(With(EmbedCommon(),
    { MM_BIND(vtkGeodesicEmbed, Trim),
      MM_BIND(vtkGeodesicEmbed, EqualAreaStrips),
      MM_BIND(vtkGeodesicEmbed, MaxPasses) }));
  folder.classes["vtkGeodesicExtract"] = Method<vtkGeodesicExtract>(With(ExtractCommon(),
    { MM_BIND(vtkGeodesicExtract, Trim),
      MM_BIND(vtkGeodesicExtract, EqualAreaStrips),
      MM_BIND(vtkGeodesicExtract, SignMargin),
      MM_BIND(vtkGeodesicExtract, SourceSearch) }));
  folder.classes["vtkGeodesicPrivateEmbed"] = Method<vtkGeodesicPrivateEmbed>(With(EmbedCommon(),
    { MM_BIND(vtkGeodesicPrivateEmbed, RecordFile),
      MM_BIND(vtkGeodesicPrivateEmbed, Regions),
      MM_BIND(vtkGeodesicPrivateEmbed, Trim),
      MM_BIND(vtkGeodesicPrivateEmbed, MaxPasses) }));
  folder.classes["vtkGeodesicPrivateExtract"] =
    Method<vtkGeodesicPrivateExtract>(With(ExtractCommon(),
      { MM_BIND(vtkGeodesicPrivateExtract, RecordFile),
        MM_BIND(vtkGeodesicPrivateExtract, MaxSourceOffsetPercent),
        MM_BIND(vtkGeodesicPrivateExtract, SourceSearch) }));

  // The stages of the method's steps, for pipelines and ParaView.
  folder.Add(
    Stage("moment-align",
      "vtkMomentAlignment",
      "Moment Alignment",
      "volume-moment alignment: centre and principal axes to the origin and coordinate axes",
      { BooleanParam(
        "inverse", "Inverse", "undo the alignment recorded in the input's AlignmentMatrix") }),
    Factory<vtkMomentAlignment>(),
    { MM_BIND(vtkMomentAlignment, Inverse) });
  {
    auto d = Stage("geodesic-distance",
      "vtkFastMarchingGeodesic",
      "Geodesic Distance",
      "fast-marching geodesic distance from the key-driven source (point array GeodesicDistance)",
      { CommonStageParams(ParamUse::Extract)[0],
        CommonStageParams(ParamUse::Extract)[1],
        BooleanParam("unfold", "UnfoldObtuse", "split obtuse angles by unfolding") });
    d.params[0].help = "the key that drives the source (bytes; else key_file)";
    d.params[0].required = false;
    d.params[2].default_value = "true";
    d.inputs.push_back(Port("Source", "a source point (the geodesic source's port 1)", true));
    d.inputs.back().blocks = false;
    folder.Add(d,
      Factory<vtkFastMarchingGeodesic>(),
      { MM_BIND_SECRET(vtkFastMarchingGeodesic, KeyBytes),
        MM_BIND(vtkFastMarchingGeodesic, KeyFile),
        MM_BIND(vtkFastMarchingGeodesic, UnfoldObtuse) });
  }
  folder.Add(Stage("geodesic-strips",
               "vtkGeodesicStrips",
               "Geodesic Strips",
               "iso-geodesic strips of equal width from GeodesicDistance (point array StripId)",
               geodesic_params::GeodesicStrips()),
    Factory<vtkGeodesicStrips>(),
    { MM_BIND(vtkGeodesicStrips, NumberOfStrips), MM_BIND(vtkGeodesicStrips, Trim) });
}
} // namespace meshmark::detail::stage_folders
