// SPDX-License-Identifier: GPL-3.0-or-later
// The metrics' parameters, described once (not installed): the stage
// descriptions (metrics_stages.cpp) take them, and each metric checks its
// properties against them before it runs (domain_check.h).
#pragma once

#include "description/param_description.h"

#include <vector>

namespace meshmark::metrics_params
{
std::vector<ParamDescription> SurfaceDistance();
std::vector<ParamDescription> MSDM2();
} // namespace meshmark::metrics_params
