// SPDX-License-Identifier: GPL-3.0-or-later
// Draco meshes: .drc files (draco_encoder's output) and the decoder glTF's
// Draco extension uses (draco_detail.h, mesh_readers.h).
#include "formats/draco_detail.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <memory>
#include <string>
#include <utility>

namespace meshmark
{
std::unique_ptr<draco::Mesh> DecodeDraco(const char* data,
  std::size_t size,
  const std::string& what,
  const ReadLimits& limits)
{
  draco::DecoderBuffer in;
  in.Init(data, size);
  // The header says whether it is a mesh; a point cloud has no faces.
  auto type = draco::Decoder::GetEncodedGeometryType(&in);
  if (!type.ok() || type.value() != draco::TRIANGULAR_MESH)
    throw InputError(what + ": not a Draco triangle mesh");
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok() || !decoded.value())
    throw InputError(
      what + ": Draco data that does not decode (" + decoded.status().error_msg_string() + ")");
  std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  if (mesh->num_points() > limits.max_vertices || mesh->num_faces() > limits.MaxFaces())
    throw InputError(what + ": more Draco points or faces than the limits");
  return mesh;
}

DracoMesh DecodeDracoMesh(const char* data,
  std::size_t size,
  int position_id,
  const std::string& what,
  const ReadLimits& limits)
{
  const std::unique_ptr<draco::Mesh> mesh = DecodeDraco(data, size, what, limits);
  const draco::Mesh& m = *mesh;
  const draco::PointAttribute* p =
    position_id >= 0 ? m.GetAttributeByUniqueId(static_cast<std::uint32_t>(position_id))
                     : m.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!p || p->num_components() != 3)
    throw InputError(what + ": the Draco data has no 3-component POSITION attribute" +
                     (position_id >= 0 ? " of id " + std::to_string(position_id) : std::string()));
  DracoMesh out;
  out.xyz.resize(3 * static_cast<std::size_t>(m.num_points()));
  for (std::uint32_t i = 0; i < m.num_points(); ++i)
  {
    float q[3];
    if (!p->ConvertValue<float, 3>(p->mapped_index(draco::PointIndex(i)), q))
      throw InputError(what + ": a Draco position that does not convert");
    for (int c = 0; c < 3; ++c)
      out.xyz[3 * i + static_cast<std::size_t>(c)] = q[c];
  }
  out.tri.resize(3 * static_cast<std::size_t>(m.num_faces()));
  for (std::uint32_t f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
    {
      const std::uint32_t v = m.face(draco::FaceIndex(f))[c].value();
      if (v >= m.num_points())
        throw InputError(what + ": a Draco face names point " + std::to_string(v) + " of " +
                         std::to_string(m.num_points()));
      out.tri[3 * f + static_cast<std::size_t>(c)] = v;
    }
  return out;
}

MeshData ParseDraco(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  DracoMesh d = DecodeDracoMesh(bytes.data(), bytes.size(), -1, name, limits);
  MeshData m;
  m.xyz = std::move(d.xyz);
  m.single_precision = true;
  m.polys.conn.assign(d.tri.begin(), d.tri.end());
  m.polys.offsets.reserve(d.tri.size() / 3 + 1);
  for (std::size_t f = 1; f <= d.tri.size() / 3; ++f)
    m.polys.offsets.push_back(static_cast<Index>(3 * f));
  return m;
}
} // namespace meshmark
