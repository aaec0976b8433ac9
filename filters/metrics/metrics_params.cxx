// SPDX-License-Identifier: GPL-3.0-or-later
#include "metrics_params.h"

namespace meshmark::metrics_params
{
std::vector<ParamDescription> SurfaceDistance()
{
  return {
    IntegerParam(
      "samples", "NumberOfSamples", 200000, 100, 100000000, "area-uniform samples per surface"),
    SeedParam("seed of the sampling")
  };
}

std::vector<ParamDescription> MSDM2()
{
  return { NumberParam("stabilising_constant",
    "StabilisingConstant",
    1,
    1e-9,
    1e9,
    "stabilising constant c on the scaled curvature") };
}
} // namespace meshmark::metrics_params
