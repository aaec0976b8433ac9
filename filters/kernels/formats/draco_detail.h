// SPDX-License-Identifier: GPL-3.0-or-later
// Draco's decoder behind the Draco readers (.drc files, glTF's
// KHR_draco_mesh_compression).
#pragma once

#include "formats/mesh_readers.h"

#include <draco/mesh/mesh.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace meshmark
{
struct DracoMesh
{
  std::vector<double> xyz;        ///< 3 per point (float32 values)
  std::vector<std::uint64_t> tri; ///< 3 per face
};

/// Decodes a Draco triangle mesh whole (every attribute). Throws
/// InputError starting with what when it does not decode, or has more
/// points or faces than the limits.
std::unique_ptr<draco::Mesh> DecodeDraco(const char* data,
  std::size_t size,
  const std::string& what,
  const ReadLimits& limits);

/// Decodes a Draco mesh's points (the POSITION attribute of unique id
/// position_id, or the first POSITION attribute when -1) and triangles.
/// Throws InputError starting with what when the data does not decode,
/// has no 3-component POSITION, or more points or faces than the limits.
DracoMesh DecodeDracoMesh(const char* data,
  std::size_t size,
  int position_id,
  const std::string& what,
  const ReadLimits& limits);
} // namespace meshmark
