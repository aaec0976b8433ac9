// SPDX-License-Identifier: GPL-3.0-or-later
#include "attacks/attack_deployment.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#include <meshoptimizer.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace meshmark
{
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

TriMesh DracoRoundTrip(const TriMesh& mesh, int bits)
{
  if (bits < kMinDracoBits || bits > kMaxDracoBits)
    throw std::invalid_argument("draco: position bits must lie in [" +
                                std::to_string(kMinDracoBits) + ", " +
                                std::to_string(kMaxDracoBits) + "], not " + std::to_string(bits));
  if (mesh.num_faces() == 0)
    throw std::invalid_argument("draco: the mesh has no faces");
  const std::unique_ptr<draco::Mesh> in = ToDraco(mesh);
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  const int speed = 10 - kDracoCompressionLevel;
  encoder.SetSpeedOptions(speed, speed);
  draco::EncoderBuffer buffer;
  const draco::Status enc = encoder.EncodeMeshToBuffer(*in, &buffer);
  if (!enc.ok())
    throw std::runtime_error(std::string("draco: encoding failed: ") + enc.error_msg());
  draco::DecoderBuffer read;
  read.Init(buffer.data(), buffer.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&read);
  if (!decoded.ok())
    throw std::runtime_error(
      std::string("draco: decoding failed: ") + decoded.status().error_msg());
  const std::unique_ptr<draco::Mesh> out = std::move(decoded).value();
  const draco::PointAttribute* a = out->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!a || a->num_components() != 3)
    throw std::runtime_error("draco: the decoded mesh has no positions");
  TriMesh r;
  r.xyz.resize(3 * out->num_points());
  for (std::uint32_t p = 0; p < out->num_points(); ++p)
  {
    float q[3];
    a->GetMappedValue(draco::PointIndex(p), q);
    for (int k = 0; k < 3; ++k)
      r.xyz[3 * p + k] = static_cast<double>(q[k]);
  }
  r.tri.resize(3 * out->num_faces());
  for (std::uint32_t f = 0; f < out->num_faces(); ++f)
  {
    const draco::Mesh::Face& face = out->face(draco::FaceIndex(f));
    for (int c = 0; c < 3; ++c)
      r.tri[3 * f + c] = static_cast<Index>(face[c].value());
  }
  return r;
}

TriMesh MeshoptSimplify(const TriMesh& mesh, double keep_percent)
{
  if (!(keep_percent > 0 && keep_percent <= 100))
    throw std::invalid_argument("meshopt-simplify: the percentage of triangles kept must lie in "
                                "(0, 100]");
  const std::size_t nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (nv > std::numeric_limits<unsigned int>::max() / 2 ||
      nf > std::numeric_limits<unsigned int>::max() / 6)
    throw std::invalid_argument("meshopt-simplify: the mesh is too large");
  std::vector<float> xyz(mesh.xyz.begin(), mesh.xyz.end());
  std::vector<unsigned int> indices(mesh.tri.begin(), mesh.tri.end());
  const auto target =
    static_cast<std::size_t>(std::llround(static_cast<double>(nf) * keep_percent / 100.0)) * 3;
  std::vector<unsigned int> kept(indices.size());
  float error = 0;
  kept.resize(meshopt_simplify(kept.data(),
    indices.data(),
    indices.size(),
    xyz.data(),
    nv,
    3 * sizeof(float),
    target,
    std::numeric_limits<float>::max(),
    0,
    &error));
  // The vertices the kept faces use, in their order.
  std::vector<Index> remap(nv, -1);
  TriMesh r;
  for (unsigned int& i : kept)
  {
    if (remap[i] < 0)
    {
      remap[i] = static_cast<Index>(r.xyz.size() / 3);
      r.xyz.insert(r.xyz.end(), &mesh.xyz[3 * i], &mesh.xyz[3 * i] + 3);
    }
    r.tri.push_back(remap[i]);
  }
  return r;
}
} // namespace meshmark
