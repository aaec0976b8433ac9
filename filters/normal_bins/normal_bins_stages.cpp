// SPDX-License-Identifier: GPL-3.0-or-later
// The normal_bins stages: the method classes, their properties each bound to the
// parameter the method's description names, and the stages of its steps
// (pipelines/stage_bindings.h; compiled into the pipelines library).
#include "stage_bindings.h"

#include "normal_bins_params.h"

#include "description/method_description.h"
#include "vtkNormalBinning.h"
#include "vtkNormalBinsEmbed.h"
#include "vtkNormalBinsExtract.h"
#include "vtkNormalConsistency.h"

namespace meshmark::detail::stage_folders
{
void normal_bins(StageFolder& folder)
{
  folder.classes["vtkNormalBinsEmbed"] = Method<vtkNormalBinsEmbed>(With(EmbedCommon(),
    { MM_BIND(vtkNormalBinsEmbed, RecordFile),
      MM_BIND(vtkNormalBinsEmbed, AvoidRecordFile),
      MM_BIND(vtkNormalBinsEmbed, Centres),
      MM_BIND(vtkNormalBinsEmbed, NumberOfBins),
      MM_BIND(vtkNormalBinsEmbed, Level),
      MM_BIND(vtkNormalBinsEmbed, RadiusDegrees),
      MM_BIND(vtkNormalBinsEmbed, AlphaDegrees),
      MM_BIND(vtkNormalBinsEmbed, BetaDegrees),
      MM_BIND(vtkNormalBinsEmbed, W1),
      MM_BIND(vtkNormalBinsEmbed, Iterations),
      MM_BIND(vtkNormalBinsEmbed, Refinements),
      MM_BIND(vtkNormalBinsEmbed, SearchRange),
      MM_BIND(vtkNormalBinsEmbed, ReduceRange),
      MM_BIND(vtkNormalBinsEmbed, Optimiser),
      MM_BIND(vtkNormalBinsEmbed, MaxEvaluations),
      MM_BIND(vtkNormalBinsEmbed, MeanCost),
      MM_BIND(vtkNormalBinsEmbed, AreaWeighted),
      MM_BIND(vtkNormalBinsEmbed, EqualRegions),
      MM_BIND(vtkNormalBinsEmbed, PreferStableBins) }));
  folder.classes["vtkNormalBinsExtract"] = Method<vtkNormalBinsExtract>(With(ExtractCommon(),
    { MM_BIND(vtkNormalBinsExtract, RecordFile),
      MM_BIND(vtkNormalBinsExtract, MaxResidualPercent),
      MM_BIND(vtkNormalBinsExtract, MinInliers),
      MM_BIND(vtkNormalBinsExtract, SkipRegistration) }));

  // The stages of the method's steps, for pipelines and ParaView.
  folder.Add(Stage("normal-consistency",
               "vtkNormalConsistency",
               "Normal Consistency",
               "consistent outward face orientation (Benedens E1); cell array Normals",
               normal_bins_params::NormalConsistency()),
    Factory<vtkNormalConsistency>(),
    { MM_BIND(vtkNormalConsistency, Rule) });
  {
    auto d = Stage("normal-binning",
      "vtkNormalBinning",
      "Normal Binning",
      "bins of face normals (Benedens E2; input oriented by normal-consistency): cell array "
      "BinId; port 1 the orientation histogram (BinArea, BinSelectedOrder, BinEligible)",
      normal_bins_params::NormalBinning());
    d.outputs.push_back(Port("Histogram", "the orientation histogram: one point per bin"));
    folder.Add(d,
      Factory<vtkNormalBinning>(),
      { MM_BIND(vtkNormalBinning, Centres),
        MM_BIND(vtkNormalBinning, NumberOfBins),
        MM_BIND(vtkNormalBinning, Level),
        MM_BIND(vtkNormalBinning, RadiusDegrees),
        MM_BIND(vtkNormalBinning, SelectedBins),
        MM_BIND(vtkNormalBinning, PreferStableBins),
        MM_BIND_SECRET(vtkNormalBinning, KeyBytes),
        MM_BIND(vtkNormalBinning, KeyFile) });
  }
}
} // namespace meshmark::detail::stage_folders
