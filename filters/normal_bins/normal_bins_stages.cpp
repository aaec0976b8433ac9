// SPDX-License-Identifier: GPL-3.0-or-later
// The normal_bins stages' filter classes and their properties, each bound to the
// parameter the method's description names (pipelines/stage_bindings.h;
// compiled into the pipelines library).
#include "stage_bindings.h"

#include "vtkNormalBinEmbed.h"
#include "vtkNormalBinExtract.h"

namespace meshmark::detail::method_stages
{
void normal_bins(MethodClasses& classes)
{
  classes["vtkNormalBinEmbed"] = Method<vtkNormalBinEmbed>(With(EmbedCommon(),
    { MM_BIND(vtkNormalBinEmbed, RecordFile),
      MM_BIND(vtkNormalBinEmbed, AvoidRecordFile),
      MM_BIND(vtkNormalBinEmbed, Centres),
      MM_BIND(vtkNormalBinEmbed, NumberOfBins),
      MM_BIND(vtkNormalBinEmbed, Level),
      MM_BIND(vtkNormalBinEmbed, RadiusDegrees),
      MM_BIND(vtkNormalBinEmbed, AlphaDegrees),
      MM_BIND(vtkNormalBinEmbed, BetaDegrees),
      MM_BIND(vtkNormalBinEmbed, W1),
      MM_BIND(vtkNormalBinEmbed, Iterations),
      MM_BIND(vtkNormalBinEmbed, Refinements),
      MM_BIND(vtkNormalBinEmbed, SearchRange),
      MM_BIND(vtkNormalBinEmbed, ReduceRange),
      MM_BIND(vtkNormalBinEmbed, Optimiser),
      MM_BIND(vtkNormalBinEmbed, MaxEvaluations),
      MM_BIND(vtkNormalBinEmbed, MeanCost),
      MM_BIND(vtkNormalBinEmbed, AreaWeighted),
      MM_BIND(vtkNormalBinEmbed, EqualRegions),
      MM_BIND(vtkNormalBinEmbed, PreferStableBins) }));
  classes["vtkNormalBinExtract"] = Method<vtkNormalBinExtract>(With(ExtractCommon(),
    { MM_BIND(vtkNormalBinExtract, RecordFile),
      MM_BIND(vtkNormalBinExtract, MaxResidualPercent),
      MM_BIND(vtkNormalBinExtract, MinInliers),
      MM_BIND(vtkNormalBinExtract, SkipRegistration) }));
}
} // namespace meshmark::detail::method_stages
