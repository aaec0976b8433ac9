// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh file formats VTK has no reader or writer for: OFF, gzip-wrapped
// files, and the JavaScript modules of the npm mesh packages
// ("exports.positions=[[x,y,z],...]; exports.cells=[[i,j,k],...]").
#pragma once

#include "mesh_readers.h"
#include "mesh_types.h"
#include "safe_output.h"

#include <string>

namespace meshmark
{
/// Whole file as bytes. Throws InputError naming the file if it is missing.
std::string ReadFileBytes(const std::string& path);

/// Decompresses a gzip stream held in memory. Throws InputError if it is
/// corrupt or expands to more than max_bytes (a gzip bomb).
std::string Gunzip(const std::string& compressed,
  const std::string& name_for_errors,
  std::uint64_t max_bytes = ReadLimits().max_expanded_bytes);

/// OFF (also COFF/NOFF headers; colours and normals are ignored).
/// Counts are checked against the limits and the file size before any
/// allocation; non-finite coordinates are refused.
PolygonMesh ParseOff(const std::string& text,
  const std::string& name_for_errors,
  const ReadLimits& limits = ReadLimits());
std::string FormatOff(const PolygonMesh& mesh);

/// Binary little-endian PLY with float32 points and "vertex_indices", the
/// layout (and header) VTK's PLY writer gives.
std::string FormatPly(const PolygonMesh& mesh);

/// OBJ "v" and "f" lines; coordinates in the shortest text that reads back
/// exactly.
std::string FormatObj(const PolygonMesh& mesh);

/// Binary STL (float32); polygons are split into fans of triangles.
std::string FormatStl(const PolygonMesh& mesh);

/// JavaScript module with `positions` and `cells` JSON arrays.
PolygonMesh ParseJsMesh(const std::string& text,
  const std::string& name_for_errors,
  const ReadLimits& limits = ReadLimits());
} // namespace meshmark
