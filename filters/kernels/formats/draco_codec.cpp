// SPDX-License-Identifier: GPL-3.0-or-later
// Draco meshes: .drc files (draco_encoder's output), the decoder glTF's
// Draco extension uses, and the encoder of .drc copies and of the draco
// attack (draco_detail.h, mesh_readers.h, mesh_formats.h).
#include "formats/draco_detail.h"
#include "formats/mesh_formats.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <limits>
#include <stdexcept>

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

namespace
{
// draco_encoder's default compression level, and the speeds it gives.
constexpr int kDracoCompressionLevel = 7;

std::unique_ptr<draco::Mesh> ToDraco(const TriMesh& m)
{
  auto d = std::make_unique<draco::Mesh>();
  const std::size_t nv = m.num_vertices(), nf = m.num_faces();
  if (nv > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
      nf > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("draco: the mesh is too large");
  d->set_num_points(static_cast<std::uint32_t>(nv));
  draco::GeometryAttribute pos;
  pos.Init(
    draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, sizeof(float) * 3, 0);
  const int id = d->AddAttribute(pos, true, static_cast<std::uint32_t>(nv));
  draco::PointAttribute* a = d->attribute(id);
  for (std::size_t v = 0; v < nv; ++v)
  {
    // Draco stores positions as 32-bit floats, as the files it reads do.
    const float p[3] = { static_cast<float>(m.xyz[3 * v]),
      static_cast<float>(m.xyz[3 * v + 1]),
      static_cast<float>(m.xyz[3 * v + 2]) };
    a->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(v)), p);
  }
  d->SetNumFaces(nf);
  for (std::size_t f = 0; f < nf; ++f)
  {
    draco::Mesh::Face face;
    for (int c = 0; c < 3; ++c)
      face[c] = draco::PointIndex(static_cast<std::uint32_t>(m.tri[3 * f + c]));
    d->SetFace(draco::FaceIndex(static_cast<std::uint32_t>(f)), face);
  }
  return d;
}
} // namespace

std::string EncodeDraco(const TriMesh& mesh, int bits)
{
  if (mesh.num_faces() == 0)
    throw std::invalid_argument("draco: the mesh has no faces");
  const std::unique_ptr<draco::Mesh> in = ToDraco(mesh);
  draco::Encoder encoder;
  if (bits > 0)
    encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  const int speed = 10 - kDracoCompressionLevel;
  encoder.SetSpeedOptions(speed, speed);
  draco::EncoderBuffer buffer;
  const draco::Status enc = encoder.EncodeMeshToBuffer(*in, &buffer);
  if (!enc.ok())
    throw std::runtime_error(std::string("draco: encoding failed: ") + enc.error_msg());
  return std::string(buffer.data(), buffer.size());
}

std::string FormatDraco(const PolygonMesh& mesh)
{
  TriMesh t;
  t.xyz = mesh.xyz;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    for (Index k = mesh.offsets[f] + 1; k + 1 < mesh.offsets[f + 1]; ++k)
      t.tri.insert(t.tri.end(),
        { mesh.conn[static_cast<std::size_t>(mesh.offsets[f])],
          mesh.conn[static_cast<std::size_t>(k)],
          mesh.conn[static_cast<std::size_t>(k + 1)] });
  return EncodeDraco(t, 0);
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
