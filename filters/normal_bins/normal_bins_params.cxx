// SPDX-License-Identifier: GPL-3.0-or-later
#include "normal_bins_params.h"

#include "description/method_description.h"

namespace meshmark::normal_bins_params
{
std::vector<ParamDescription> NormalConsistency()
{
  return { ChoiceParam("rule",
    "Rule",
    { "connectivity", "centre" },
    "connectivity",
    "by propagation over the connectivity, or the paper's centre-of-mass rule") };
}

std::vector<ParamDescription> NormalBinning()
{
  std::vector<ParamDescription> p = { ChoiceParam("centres",
                                        "Centres",
                                        { "icosahedron", "spread", "key" },
                                        "spread",
                                        "bin centres: a subdivided icosahedron, n evenly spread, "
                                        "or drawn from the key"),
    IntegerParam("bins", "NumberOfBins", 100, 1, 10000, "candidate bins (spread, key)"),
    IntegerParam("level", "Level", 2, 0, 5, "icosahedron subdivisions (2: 162 bins)"),
    NumberParam("radius", "RadiusDegrees", 10, 0.01, 90, "bin radius in degrees"),
    IntegerParam("selected",
      "SelectedBins",
      0,
      0,
      10000,
      "bits whose bins to show in BinSelectedOrder (needs the key)"),
    BooleanParam("stable_bins", "PreferStableBins", "only bins likely to survive are eligible"),
    CommonStageParams(ParamUse::Extract)[0],
    CommonStageParams(ParamUse::Extract)[1] };
  p[p.size() - 2].required = false;
  p[p.size() - 2].help = "the key that orders the bins (bytes; else key_file)";
  return p;
}
} // namespace meshmark::normal_bins_params
