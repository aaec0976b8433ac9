// SPDX-License-Identifier: GPL-3.0-or-later
#include "geodesic_params.h"

namespace meshmark::geodesic_params
{
std::vector<ParamDescription> GeodesicStrips()
{
  return { IntegerParam("strips", "NumberOfStrips", 64, 1, 4096, "number of strips"),
    NumberParam("trim", "Trim", 0.01, 0, 0.4, "fraction of the surface area ignored at each end") };
}

std::vector<ParamDescription> MomentDomain()
{
  return { ChoiceParam("domain",
    "Domain",
    { "volume", "surface" },
    "volume",
    "the moments that align: of the enclosed volume or of the surface") };
}
} // namespace meshmark::geodesic_params
