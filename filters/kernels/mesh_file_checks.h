// SPDX-License-Identifier: GPL-3.0-or-later
// Structural checks run before a file is handed to a VTK reader that would
// crash or silently misread it: VTK 9.1's PLY reader crashes on truncated
// files, and its OBJ reader reads unparseable coordinates such as "inf" as
// numbers. Each check throws InputError with the file name and the problem.
#pragma once

#include <string>

namespace meshmark
{
/// Verifies a PLY file's header and that its body holds every element the
/// header declares (ASCII and both binary layouts).
void CheckPlyComplete(const std::string& bytes, const std::string& name);

/// Verifies that every "v" line of an OBJ file has three finite numbers.
void CheckObjVertices(const std::string& bytes, const std::string& name);
} // namespace meshmark
