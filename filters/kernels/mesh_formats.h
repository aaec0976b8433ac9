// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh file formats VTK has no reader or writer for: OFF, gzip-wrapped
// files, and the JavaScript modules of the npm mesh packages
// ("exports.positions=[[x,y,z],...]; exports.cells=[[i,j,k],...]").
#pragma once

#include "mesh_types.h"

#include <string>

namespace meshmark
{
/// Whole file as bytes. Throws InputError naming the file if it is missing.
std::string ReadFileBytes(const std::string& path);

/// Writes bytes to path through a temporary file beside it and a rename, so
/// a failure never leaves a partial file. Throws std::runtime_error.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

/// Decompresses a gzip stream held in memory (throws InputError if corrupt).
std::string Gunzip(const std::string& compressed, const std::string& name_for_errors);

/// OFF (also COFF/NOFF headers; colours and normals are ignored).
PolygonMesh ParseOff(const std::string& text, const std::string& name_for_errors);
std::string FormatOff(const PolygonMesh& mesh);

/// JavaScript module with `positions` and `cells` JSON arrays.
PolygonMesh ParseJsMesh(const std::string& text, const std::string& name_for_errors);
} // namespace meshmark
