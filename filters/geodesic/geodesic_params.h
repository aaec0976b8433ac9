// SPDX-License-Identifier: GPL-3.0-or-later
// The geodesic steps' parameters, described once (not installed): the
// stage descriptions (geodesic_stages.cpp) take them, and the stages check
// their properties against them before they run (domain_check.h).
#pragma once

#include "description/param_description.h"

#include <vector>

namespace meshmark::geodesic_params
{
std::vector<ParamDescription> GeodesicStrips();
/// The moments that align a mesh (the Domain property of the alignment,
/// the source and the geodesic methods' classes; C++ only, not a stage
/// parameter: each method fixes it).
std::vector<ParamDescription> MomentDomain();
} // namespace meshmark::geodesic_params
