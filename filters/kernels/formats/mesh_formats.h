// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh file formats VTK has no reader or writer for: OFF, gzip-wrapped
// files, and the JavaScript modules of the npm mesh packages
// ("exports.positions=[[x,y,z],...]; exports.cells=[[i,j,k],...]").
#pragma once

#include "formats/mesh_readers.h"
#include "formats/safe_output.h"
#include "mesh/mesh_types.h"

#include <cstdint>
#include <string>

namespace meshmark
{
/// Files read whole: at most this many bytes unless the caller says less
/// (a key, a record, a job file); a device or pipe such as /dev/zero
/// otherwise reads until memory runs out.
constexpr std::uint64_t kMaxFileBytes = std::uint64_t(2) << 30;

/// Whole file as bytes. Throws InputError naming the file if it is
/// missing, unreadable or longer than max_bytes.
std::string ReadFileBytes(const std::string& path, std::uint64_t max_bytes = kMaxFileBytes);

/// Decompresses a gzip stream held in memory. Throws InputError if it is
/// corrupt or expands to more than max_bytes (a gzip bomb).
std::string Gunzip(const std::string& compressed,
  const std::string& name_for_errors,
  std::uint64_t max_bytes = ReadLimits().max_expanded_bytes);

/// The bytes as a gzip stream (deflate at level 9, no name and no time in
/// the header: the same bytes give the same file).
std::string Gzip(const std::string& bytes);

/// OFF (also COFF/NOFF headers; colours and normals are ignored).
/// Counts are checked against the limits and the file size before any
/// allocation; non-finite coordinates are refused.
PolygonMesh ParseOff(const std::string& text,
  const std::string& name_for_errors,
  const ReadLimits& limits = ReadLimits());
/// The mesh as OFF text: coordinates at full precision ("%.17g"), faces of
/// any size. Precondition: every index of mesh.conn is below num_vertices().
std::string FormatOff(const PolygonMesh& mesh);
/// Appends v as printf's "%.17g" writes it (which reads back exactly).
void AppendRoundTrip(std::string& out, double v);

/// Per-point attributes a PLY or OBJ copy carries (each empty, or one
/// tuple per point): normals (3), texture coordinates (2), colours
/// (color_components 3 or 4, PLY only).
struct PointAttributes
{
  std::vector<float> normals, uv;
  std::vector<std::uint8_t> colors;
  int color_components = 0;
};

/// Binary little-endian PLY with float32 points and "vertex_indices", the
/// layout (and header) VTK's PLY writer gives; with attributes, also the
/// vertex properties nx ny nz, u v, red green blue [alpha].
std::string FormatPly(const PolygonMesh& mesh, const PointAttributes& attributes = {});

/// OBJ "v" and "f" lines; coordinates in the shortest text that reads back
/// exactly; with attributes, "vt" and "vn" lines (one per point) and faces
/// "f v/vt/vn".
std::string FormatObj(const PolygonMesh& mesh, const PointAttributes& attributes = {});

/// Binary STL (float32); polygons are split into fans of triangles.
std::string FormatStl(const PolygonMesh& mesh);

/// The triangle mesh as Draco bytes, with draco_encoder's default options
/// (compression level 7): its positions quantized to `bits` bits, or, with
/// bits 0, kept as they are (32-bit floats). Draco may reorder the points.
/// Throws std::invalid_argument for a mesh without faces or too large,
/// std::runtime_error when Draco fails.
std::string EncodeDraco(const TriMesh& mesh, int bits);
/// A .drc file of the mesh (polygons as fans), positions not quantized.
std::string FormatDraco(const PolygonMesh& mesh);

/// JavaScript module with `positions` and `cells` JSON arrays.
PolygonMesh ParseJsMesh(const std::string& text,
  const std::string& name_for_errors,
  const ReadLimits& limits = ReadLimits());
} // namespace meshmark
