// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 assets (.gltf with external or embedded buffers, and .glb),
// read by MeshMark's own parser over nlohmann's JSON (in the file's key
// order) and, for KHR_draco_mesh_compression, Draco's decoder.
//
// The surface read is the default scene flattened: every triangle
// primitive (modes TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN) of every node,
// its POSITION accessor through the node's world transform, one block of
// points per node and accessor (a mesh used by n nodes gives n blocks;
// primitives of one node sharing an accessor share its block). Points and
// lines are not part of it. Skinned and morphed meshes are read in their
// bind pose (the base POSITION, the node transforms; no joints, no
// targets). Sparse accessors are refused.
//
// Untrusted like every input: counts and offsets are checked against the
// buffers before anything is read, external URIs must be relative names
// inside the asset's folder (through the input policy), data: URIs must be
// strict base64, a node reached twice (a cycle) is refused.
#pragma once

#include "formats/mesh_readers.h"

#include <string>
#include <vector>

namespace meshmark
{
/// The flattened default scene (above). name is the file's path: external
/// buffers are found beside it. Throws InputError naming the file.
MeshData ParseGltf(const std::string& bytes, const std::string& name, const ReadLimits& limits);

/// A file of a glTF copy: its path and bytes.
struct GltfOutput
{
  std::string path, bytes;
};

/// The asset `bytes` (read from `name`) with its points moved to `xyz`
/// (3 per point of ParseGltf's surface, world coordinates), written as
/// `copy` (.glb or .gltf, as the input): each POSITION element takes the
/// mean, over the nodes that use it, of its displacement brought back
/// into the mesh's own frame (one vertex buffer per mesh: an instanced
/// mesh gets the same displacement in every instance); POSITION min/max
/// recomputed; NORMAL (and TANGENT's xyz) turned with the faces around each
/// vertex; everything else kept (the JSON's keys in order, materials,
/// textures, images' bytes, animations, skins, cameras, extensions,
/// extras, other GLB chunks). A .gltf buffer that holds positions or
/// normals is written anew beside the copy, named after it (copy stem
/// ".bin", or stem "-<buffer>.bin" when several), and its uri renamed; a
/// data: URI is rewritten in place. Values keep their component type
/// (quantized ones rounded, KHR_mesh_quantization). Draco-compressed
/// primitives are written decompressed (their attributes and indices
/// decoded into the accessors the file declares, in the GLB's chunk or a new
/// buffer; the extension taken off). The first output is the copy itself.
/// Throws std::invalid_argument when xyz does not fit the surface,
/// InputError for a malformed file.
std::vector<GltfOutput> PatchGltf(const std::string& bytes,
  const std::string& name,
  const std::string& copy,
  const std::vector<double>& xyz,
  const ReadLimits& limits = ReadLimits());

/// The files a glTF names beside itself that its copies need as they are:
/// external images, and external buffers that PatchGltf does not rewrite
/// (relative names, percent-decoded; data: URIs and names leaving the
/// folder are not listed). Throws InputError for a malformed file.
std::vector<std::string> GltfCompanionNames(const std::string& bytes, const std::string& name);

/// A mesh as a new glTF asset: one node, one mesh, one primitive (float32
/// positions, uint32 triangle indices: polygons as fans); a .glb (binary
/// chunk) or a .gltf (the buffer as a data: URI).
std::string FormatGlb(const PolygonMesh& mesh);
std::string FormatGltf(const PolygonMesh& mesh);
} // namespace meshmark
