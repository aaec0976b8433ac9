// SPDX-License-Identifier: GPL-3.0-or-later
// MeshMark's own parsers for the mesh files it reads from untrusted sources:
// PLY (ASCII and both binary byte orders), legacy VTK polydata (ASCII and
// binary, file versions up to 5.1), STL (ASCII and binary) and OBJ. VTK
// 9.1's PLY and legacy readers crash on malformed files, and its OBJ reader
// takes "inf" for a number and splits points at seams, so none is used on
// input.
//
// Every parser checks each count against the bytes left in the file before
// it allocates anything, with overflow-safe arithmetic, and against the
// caller's limits; every problem throws InputError naming the file and
// what is wrong. The points a parser returns equal VTK's readers' points
// (float32 coordinates stay float32: single_precision).
#pragma once

#include "mesh/mesh_types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace meshmark
{
/// Limits on what a reader accepts, checked before any allocation.
struct ReadLimits
{
  /// Default admits meshes of 2 million vertices with room to spare.
  static constexpr std::uint64_t kDefaultMaxVertices = 20000000;
  /// Default cap on a gzip file's expanded size, in MiB.
  static constexpr std::uint64_t kDefaultMaxExpandedMiB = 2048;
  /// The largest caps a reader takes (the smallest: 1).
  static constexpr std::uint64_t kLargestMaxVertices = 1000000000000ULL;
  static constexpr std::uint64_t kLargestMaxExpandedMiB = 1ULL << 30;

  std::uint64_t max_vertices = kDefaultMaxVertices;
  /// Faces (and cell index entries / 3) are capped at 4x the vertex cap.
  std::uint64_t MaxFaces() const { return 4 * max_vertices; }
  std::uint64_t max_expanded_bytes = kDefaultMaxExpandedMiB << 20;
};

/// Cells of one kind: cell c uses conn[offsets[c] .. offsets[c+1]).
struct CellList
{
  std::vector<Index> offsets{ 0 };
  std::vector<Index> conn;
  std::size_t size() const { return offsets.size() - 1; }
};

/// A mesh as read from a file: points, cells by kind, optional normals and
/// colours (as VTK's PLY reader names them: "Normals", "RGB"/"RGBA").
struct MeshData
{
  std::vector<double> xyz;       ///< 3 per point
  bool single_precision = false; ///< the file stores float32 coordinates
  CellList verts, lines, polys, strips;
  std::vector<float> normals;              ///< empty or 3 per point
  std::vector<float> uv;                   ///< empty or 2 per point (texture coordinates)
  std::vector<std::uint8_t> colors;        ///< empty or color_components per point
  int color_components = 0;                ///< 0, 3 or 4
  std::vector<int> material_ids;           ///< empty or one per poly (OBJ usemtl; -1: none)
  std::vector<std::string> material_names; ///< the names material_ids index
  std::size_t num_points() const { return xyz.size() / 3; }
};

/// PLY, `ply` magic, ASCII or binary of either byte order. Reads the
/// "vertex" element (x, y, z of any scalar type; nx/ny/nz; u/v, texture_u/
/// texture_v or s/t; red/green/blue [alpha]) and the "face" element's "vertex_indices" (or
/// "vertex_index") list; other elements and properties are checked and skipped. A file without a
/// face element is a point cloud (no polys).
MeshData ParsePly(const std::string& bytes, const std::string& name, const ReadLimits& limits);
/// The PLY file's bytes with only its vertices' x, y, z (and nx, ny, nz,
/// when it has them and `normals` holds 3 per vertex) replaced: every other
/// element, property, header line (comment, obj_info) and byte kept, ASCII
/// or binary in its byte order. The values are written in their property's
/// type (float32 or float64). Throws std::invalid_argument when xyz does not
/// hold 3 values per vertex or a patched property is an integer; InputError
/// for a malformed file (as ParsePly).
std::string PatchPly(const std::string& bytes,
  const std::string& name,
  const std::vector<double>& xyz,
  const std::vector<double>& normals,
  const ReadLimits& limits = ReadLimits());

/// Legacy VTK `# vtk DataFile Version` files holding POLYDATA: POINTS,
/// VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS (the old "n size" layout and
/// the 5.x OFFSETS/CONNECTIVITY one), ASCII or BINARY (big-endian). Field,
/// point and cell data sections are checked to their end and not kept.
MeshData ParseLegacyVtk(const std::string& bytes,
  const std::string& name,
  const ReadLimits& limits);

/// STL, ASCII ("solid ... endsolid") or binary (80-byte header, a count and
/// 50 bytes per triangle, exactly). Vertices with equal coordinates are
/// merged in order of first use and triangles made degenerate by that
/// merge dropped, as VTK's STL reader does; points are float32.
MeshData ParseStl(const std::string& bytes, const std::string& name, const ReadLimits& limits);

/// OBJ: one point per "v" line (in order; a vertex's w or colour values
/// are ignored), "f" faces, "l" lines and "p" points with their v, v/vt,
/// v//vn or v/vt/vn corners (negative indices count back from the last
/// defined so far), and "usemtl" materials (material_names in order of
/// first use; material_ids per face, -1 before any usemtl). Texture
/// coordinates and normals come as one value per point only when every
/// face corner of each point names the same values (an OBJ with seams
/// keeps them in its own lines, which PatchObj copies). Every number must be
/// finite and every index in range; counts are checked against the limits.
MeshData ParseObj(const std::string& bytes, const std::string& name, const ReadLimits& limits);
/// The OBJ file's bytes with only the three numbers of its "v" lines
/// replaced by xyz (3 per vertex, in the shortest text that reads back
/// exactly; a vertex whose position did not change keeps its text) and
/// each "vn" line turned with the surface it stands for: by the rotation
/// that takes the area-weighted normal of the faces whose corners name it,
/// before, to that normal after (a normal that did not change, at float
/// precision, keeps its text). Every other line and byte is kept (mtllib, usemtl, g, o, s,
/// comments, vt, faces as written, a vertex's w or colours). Throws
/// std::invalid_argument when xyz does not hold 3 values per vertex;
/// InputError for a malformed file (as ParseObj).
std::string PatchObj(const std::string& bytes,
  const std::string& name,
  const std::vector<double>& xyz,
  const ReadLimits& limits = ReadLimits());
/// The file names an OBJ's "mtllib" lines give, as written.
std::vector<std::string> ObjMaterialLibraries(const std::string& bytes);
/// The texture files a material library names (map_Kd, map_Bump, bump,
/// disp, decal, refl, norm...: the last word of each such line), as written.
std::vector<std::string> MtlTextureFiles(const std::string& bytes);

/// Draco (.drc, as draco_encoder writes): a triangle mesh's POSITION
/// attribute (float32 points, one per Draco point) and faces. Point clouds
/// are refused. Draco's decoder allocates as the stream says: the counts
/// are checked against the limits after decoding.
MeshData ParseDraco(const std::string& bytes, const std::string& name, const ReadLimits& limits);

/// Checks that the XML part of a .vtp file (before its appended data) nests
/// elements at most max_depth deep; VTK's XML parser recurses per level.
void CheckXmlDepth(const std::string& bytes, const std::string& name, int max_depth = 64);

/// Checks a .vtp file before VTK's XML reader sees it, which trusts what
/// the file says and allocates by it: the nesting depth; the Piece counts
/// against the limits; and for every binary DataArray (inline base64, or
/// appended raw or base64), its size header, or with a compressor its
/// block header, against the bytes the file holds and the limits.
void CheckVtp(const std::string& bytes, const std::string& name, const ReadLimits& limits);
} // namespace meshmark
