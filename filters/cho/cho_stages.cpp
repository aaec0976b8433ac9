// SPDX-License-Identifier: GPL-3.0-or-later
// The cho stages' filter classes and their properties, each bound to the
// parameter the method's description names (pipelines/stage_bindings.h;
// compiled into the pipelines library).
#include "stage_bindings.h"

#include "vtkChoEmbed.h"
#include "vtkChoExtract.h"

namespace meshmark::detail::stage_folders
{
void cho(StageFolder& folder)
{
  folder.classes["vtkChoEmbed"] = Method<vtkChoEmbed>(
    With(EmbedCommon(), { MM_BIND(vtkChoEmbed, AreaWeighted), MM_BIND(vtkChoEmbed, MaxPasses) }));
  folder.classes["vtkChoExtract"] =
    Method<vtkChoExtract>(With(ExtractCommon(), { MM_BIND(vtkChoExtract, AreaWeighted) }));
}
} // namespace meshmark::detail::stage_folders
