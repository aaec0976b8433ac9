// SPDX-License-Identifier: GPL-3.0-or-later
// The attacks' parameters, described once (not installed): the stage
// descriptions (attacks_stages.cpp) take them, and each attack checks its
// properties against them before it runs (CheckDomains, domain_check.h),
// so that the command, pipelines, ParaView and C++ refuse the same values.
#pragma once

#include "description/param_description.h"

#include <vector>

namespace meshmark::attack_params
{
using Params = std::vector<ParamDescription>;
/// A level series (time steps) on an attack with a numeric level.
Params SeriesParams(const char* example);
/// The common properties of every attack (vtkMeshMarkAttack): its seed and
/// level series.
Params Common();

Params Noise();
Params Smooth();
Params SincSmooth();
Params Quantize();
Params Simplify();
Params Cluster();
Params Subdivide();
Params Remesh();
Params Crop();
Params Similarity();
Params Reorder();
Params Draco();
Params MeshoptSimplify();
Params Average();
} // namespace meshmark::attack_params
