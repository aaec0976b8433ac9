// SPDX-License-Identifier: GPL-3.0-or-later
// Cho et al. 2007, methods I and II (cho-mean, cho-var): how the method is described once
// (method_description.h) for the command, the pipelines, the bench and the ParaView plugin. The
// list of methods (`meshmark methods`) calls this function for the method's folder
// (cmake/MeshMarkKernels.cmake, MESHMARK_METHODS).
#pragma once

#include "description/method_description.h"

#include <vector>

namespace meshmark::method_list
{
/// Appends the folder's methods, in the order the command lists them.
void cho(std::vector<MethodDescription>& methods);
} // namespace meshmark::method_list
