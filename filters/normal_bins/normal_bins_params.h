// SPDX-License-Identifier: GPL-3.0-or-later
// The normal bins' step stages' parameters, described once (not
// installed): the stage descriptions (normal_bins_stages.cpp) take them,
// and the stages check their properties against them before they run
// (domain_check.h).
#pragma once

#include "description/param_description.h"

#include <vector>

namespace meshmark::normal_bins_params
{
std::vector<ParamDescription> NormalConsistency();
std::vector<ParamDescription> NormalBinning();
} // namespace meshmark::normal_bins_params
