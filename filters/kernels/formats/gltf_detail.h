// SPDX-License-Identifier: GPL-3.0-or-later
// What the glTF reader and the faithful copy share (gltf.h): the file
// loaded (JSON in its key order, the buffers' bytes), accessors checked
// against their buffers, and the default scene's triangle primitives in
// world coordinates.
#pragma once

#include "formats/mesh_readers.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace meshmark::gltf_detail
{
using ojson = nlohmann::ordered_json;
using Mat4 = std::array<double, 16>; // column-major, as glTF stores it

/// Where a buffer's bytes come from.
enum class Source
{
  GlbChunk, ///< the GLB's BIN chunk
  DataUri,  ///< a data: URI in the JSON (base64)
  File      ///< a file beside the asset
};

struct Buffer
{
  Source source = Source::File;
  std::string uri;   ///< as written (File: percent-decoded relative path)
  std::string bytes; ///< exactly byteLength bytes
};

/// A loaded .gltf or .glb: the JSON (ordered as written) and the buffers.
struct Asset
{
  std::string name, folder;
  bool glb = false;
  ojson doc;
  std::vector<Buffer> buffers;
  /// GLB chunks after JSON and BIN (type, data), kept as they are.
  std::vector<std::pair<std::uint32_t, std::string>> other_chunks;
};

/// Loads the file: the GLB container or the JSON, every buffer (GLB chunk,
/// data: URI, or a relative file inside the asset's folder, through the
/// input policy), each checked against its byteLength and the limits.
/// Throws InputError naming the file.
Asset Load(const std::string& bytes, const std::string& name, const ReadLimits& limits);

/// An accessor's elements in their buffer: element i, component c is at
/// buffer bytes [offset + i * stride + c * component_size, ...).
struct Accessor
{
  int index = -1;
  int buffer = -1; ///< -1: no bufferView (all zeros)
  std::uint64_t offset = 0, stride = 0, count = 0;
  int components = 0;     ///< 1 (SCALAR), 2, 3, 4 (VEC2-4)
  int component_type = 0; ///< 5120 byte ... 5126 float
  int component_size = 0;
  bool normalized = false;
};

/// The accessor with its bounds checked (every element inside its
/// bufferView, the view inside its buffer); `type` the type it must have
/// ("VEC3", "SCALAR", ...) or "" for any. Sparse accessors are refused.
Accessor View(const Asset& a, const ojson& index, const char* type, const char* role);

/// Component c of element i as a number (normalized integers mapped to
/// [-1, 1] or [0, 1] as the specification says).
double Get(const Asset& a, const Accessor& acc, std::uint64_t i, int c);
/// An index accessor's element i (unsigned byte, short or int).
std::uint64_t GetIndex(const Asset& a, const Accessor& acc, std::uint64_t i);

/// One triangle primitive of one node of the default scene.
struct Instance
{
  int node = -1, mesh = -1, primitive = -1;
  Mat4 world{};
  int position = -1;          ///< its POSITION accessor (-1 for a Draco primitive)
  std::uint64_t first = 0;    ///< its points' first index in the mesh read
  std::uint64_t count = 0;    ///< its points
  bool shares_points = false; ///< uses the points of an earlier primitive of this node
  bool draco = false;         ///< KHR_draco_mesh_compression
  /// Its triangles: the mesh read's polys.conn[corner_begin, corner_end).
  std::size_t corner_begin = 0, corner_end = 0;
};

/// The default scene's triangle primitives (modes 4, 5, 6) in traversal
/// order with their points (world coordinates) and triangles. A POSITION
/// accessor gives one block of points per node that uses it.
struct Scene
{
  std::vector<Instance> instances;
  MeshData mesh;
};
Scene Flatten(const Asset& a, const ReadLimits& limits);

/// The bytes of a KHR_draco_mesh_compression extension's bufferView (ext
/// checked: a bufferView inside its buffer, a POSITION attribute id).
std::pair<const char*, std::size_t> DracoBytes(const Asset& a,
  const ojson& ext,
  const std::string& what);

/// A URI's %XX escapes decoded.
std::string PercentDecoded(const std::string& uri);

/// The world matrix's linear part inverted, or false when singular.
bool InverseLinear(const Mat4& m, std::array<double, 9>& inv);
} // namespace meshmark::gltf_detail
