// SPDX-License-Identifier: GPL-3.0-or-later
// 3MF (3D Manufacturing Format) through lib3mf 1.8's C interface.
//
// The surface read is the build flattened: every build item's object, its
// mesh objects reached through components, each vertex through the item's
// and the components' transforms, one block of points per path (a mesh
// object used by several items or components gives a block each).
//
// A copy is the model with each mesh object's vertices moved by the mean,
// over the paths that use it, of their displacement brought back into the
// object's frame, written again by lib3mf: objects, components, build
// items and their transforms, triangles with their property indices,
// base materials, colours, textures, names, part numbers, UUIDs and
// metadata are kept as lib3mf models them (the XML is lib3mf's, not the
// original's bytes); attachments of the relationship types registered
// before reading (textures, thumbnails, print tickets) are kept.
#pragma once

#include "formats/mesh_readers.h"

#include <string>
#include <vector>

namespace meshmark
{
/// The flattened build (above). Throws InputError naming the file when
/// lib3mf refuses it, a transform is not finite, components nest deeper
/// than 32 levels or refer to themselves, or counts exceed the limits.
MeshData ParseThreeMf(const std::string& bytes, const std::string& name, const ReadLimits& limits);

/// The model `bytes` with its points moved to `xyz` (3 per point of
/// ParseThreeMf's surface), as 3MF bytes. Throws std::invalid_argument when
/// xyz does not fit, InputError as ParseThreeMf.
std::string PatchThreeMf(const std::string& bytes,
  const std::string& name,
  const std::vector<double>& xyz,
  const ReadLimits& limits = ReadLimits());

/// A mesh as a new 3MF model: one mesh object (polygons as fans), one
/// build item.
std::string FormatThreeMf(const PolygonMesh& mesh);
} // namespace meshmark
