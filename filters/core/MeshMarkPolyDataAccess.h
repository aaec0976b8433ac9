// SPDX-License-Identifier: GPL-3.0-or-later
// Maps vtkPolyData onto the kernels' plain mesh types (private header).
#pragma once

#include "mesh_types.h"

#include <string>

class vtkPolyData;

namespace meshmark
{
/// Copies points and triangles out of pd. Returns "" or why it cannot
/// (no points, or cells that are not triangles: run the sanitize stage).
std::string TrianglesFromPolyData(vtkPolyData* pd, TriMesh& mesh);

/// out = structure, point/cell/field data of in, with points set to xyz
/// (kept in the input's point precision).
void CopyWithPoints(vtkPolyData* in, const std::vector<double>& xyz, vtkPolyData* out);
} // namespace meshmark
