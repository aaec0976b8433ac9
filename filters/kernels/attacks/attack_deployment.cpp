// SPDX-License-Identifier: GPL-3.0-or-later
#include "attacks/attack_deployment.h"

#include "formats/draco_detail.h"
#include "formats/mesh_formats.h"

#include <meshoptimizer.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace meshmark
{
TriMesh DracoRoundTrip(const TriMesh& mesh, int bits)
{
  if (bits < kMinDracoBits || bits > kMaxDracoBits)
    throw std::invalid_argument("draco: position bits must lie in [" +
                                std::to_string(kMinDracoBits) + ", " +
                                std::to_string(kMaxDracoBits) + "], not " + std::to_string(bits));
  if (mesh.num_faces() == 0)
    throw std::invalid_argument("draco: the mesh has no faces");
  const std::string bytes = EncodeDraco(mesh, bits);
  const DracoMesh d = DecodeDracoMesh(bytes.data(), bytes.size(), -1, "draco", ReadLimits());
  TriMesh r;
  r.xyz = d.xyz;
  r.tri.assign(d.tri.begin(), d.tri.end());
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
