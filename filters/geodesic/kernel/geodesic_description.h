// SPDX-License-Identifier: GPL-3.0-or-later
// Luo & Bors 2011, ProMean and ProVar, and MeshMark's geodesic-robust and geodesic-private: how the
// method is described once (method_description.h) for the command, the pipelines, the bench and the
// ParaView plugin. The list of methods (`meshmark methods`) calls this function for the method's
// folder (cmake/MeshMarkKernels.cmake, MESHMARK_METHODS).
#pragma once

#include "description/method_description.h"

#include <vector>

namespace meshmark::method_list
{
/// Appends the folder's methods, in the order the command lists them.
void geodesic(std::vector<MethodDescription>& methods);
} // namespace meshmark::method_list
