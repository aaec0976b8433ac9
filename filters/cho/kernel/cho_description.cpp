// SPDX-License-Identifier: GPL-3.0-or-later
#include "cho_description.h"

#include "cho_vertex_norm.h"

namespace meshmark
{
namespace
{
MethodDescription Cho(int variant)
{
  MethodDescription m;
  m.name = variant == 0 ? "cho-mean" : "cho-var";
  m.title = variant == 0 ? "Cho et al. 2007, method I: vertex-norm histogram bin means"
                         : "Cho et al. 2007, method II: vertex-norm histogram bin variances";
  m.reference = "J.-W. Cho, R. Prost, H.-Y. Jung, An oblivious watermarking for 3-D polygonal "
                "meshes using distribution of vertex norms, IEEE TSP 55(1), 2007";
  m.blind = true;
  m.strength_meaning = "the paper's alpha: the shift of each bin's statistic";
  m.default_strength = variant == 0 ? kChoMeanDefaultStrength : kChoVarianceDefaultStrength;
  m.max_strength = kChoMaxStrength;
  m.calibration_ceiling = kChoCalibrationCeiling;
  m.embed_class = "vtkChoEmbed";
  m.extract_class = "vtkChoExtract";
  m.variant = variant;
  m.params = {
    { BooleanParam("area_weighted",
        "AreaWeighted",
        "surface centre of mass and area-weighted bin statistics (resampling disturbs them less)"),
      ParamUse::Both },
    { IntegerParam(
        "max_passes", "MaxPasses", 4, 1, 20, "re-embedding passes while the centre of mass drifts"),
      ParamUse::Embed },
  };
  return m;
}

} // namespace

void method_list::cho(std::vector<MethodDescription>& methods)
{
  methods.push_back(Cho(0));
  methods.push_back(Cho(1));
}
} // namespace meshmark
