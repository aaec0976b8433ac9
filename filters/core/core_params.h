// SPDX-License-Identifier: GPL-3.0-or-later
// The core stages' parameters, described once (not installed): the stage
// descriptions (core_stages.cpp) take them, and each stage checks its
// properties against them before it runs (domain_check.h).
#pragma once

#include "description/param_description.h"

#include <vector>

namespace meshmark::core_params
{
std::vector<ParamDescription> Sanitize();
std::vector<ParamDescription> Restore();
} // namespace meshmark::core_params
