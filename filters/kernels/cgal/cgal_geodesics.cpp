// SPDX-License-Identifier: GPL-3.0-or-later
#include "cgal/cgal_geodesics.h"

#include "geometry/triangle_bvh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <array>
#include <stdexcept>

namespace meshmark
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using VertexIndex = Mesh::Vertex_index;

// Vertex i of the view becomes vertex i of the CGAL mesh, face f face f.
Mesh Build(const TriMeshView& m)
{
  Mesh out;
  for (std::size_t i = 0; i < m.num_vertices; ++i)
    out.add_vertex(K::Point_3(m.xyz[3 * i], m.xyz[3 * i + 1], m.xyz[3 * i + 2]));
  for (std::size_t f = 0; f < m.num_faces; ++f)
  {
    const auto face = out.add_face(VertexIndex(static_cast<Mesh::size_type>(m.tri[3 * f])),
      VertexIndex(static_cast<Mesh::size_type>(m.tri[3 * f + 1])),
      VertexIndex(static_cast<Mesh::size_type>(m.tri[3 * f + 2])));
    if (face == Mesh::null_face())
      throw InputError("CGAL geodesics: the mesh is not a manifold triangle mesh");
  }
  return out;
}
} // namespace

std::vector<double> CgalExactGeodesicDistances(const TriMeshView& m, const SurfacePoint& source)
{
  using Traits = CGAL::Surface_mesh_shortest_path_traits<K, Mesh>;
  using ShortestPath = CGAL::Surface_mesh_shortest_path<Traits>;
  const Mesh mesh = Build(m);
  const Index* t = m.tri + 3 * source.face;
  double closest[3], w[3];
  ClosestPointOnTriangle(
    source.point.data(), m.xyz + 3 * t[0], m.xyz + 3 * t[1], m.xyz + 3 * t[2], closest, w);
  // CGAL's barycentric coordinates follow its own corner order for the
  // face: take the rotation of ours that gives back the source point.
  const Mesh::Face_index face(static_cast<Mesh::size_type>(source.face));
  std::array<Index, 3> corner{};
  auto h = mesh.halfedge(face);
  for (int k = 0; k < 3; ++k, h = mesh.next(h))
    corner[static_cast<std::size_t>(k)] = static_cast<Index>(mesh.source(h));
  Traits::Barycentric_coordinates bc{ { 0, 0, 0 } };
  double bestErr = 1e300;
  for (int shift = 0; shift < 3; ++shift)
  {
    std::array<double, 3> c{};
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        if (t[j] == corner[static_cast<std::size_t>((k + shift) % 3)])
          c[static_cast<std::size_t>(k)] = w[j];
    const Traits::Barycentric_coordinates cand{ { c[0], c[1], c[2] } };
    const auto p = ShortestPath::point(face, cand, mesh);
    const double err = CGAL::squared_distance(p, K::Point_3(closest[0], closest[1], closest[2]));
    if (err < bestErr)
    {
      bestErr = err;
      bc = cand;
    }
  }
  ShortestPath sp(mesh);
  sp.add_source_point(face, bc);
  sp.build_sequence_tree();
  std::vector<double> d(m.num_vertices);
  for (std::size_t i = 0; i < m.num_vertices; ++i)
    d[i] =
      sp.shortest_distance_to_source_points(VertexIndex(static_cast<Mesh::size_type>(i))).first;
  return d;
}

std::vector<double> CgalHeatGeodesicDistances(const TriMeshView& m,
  Index source_vertex,
  bool intrinsic_delaunay)
{
  Mesh mesh = Build(m);
  auto dist = mesh.add_property_map<VertexIndex, double>("v:distance", 0.0).first;
  const VertexIndex src(static_cast<Mesh::size_type>(source_vertex));
  if (intrinsic_delaunay)
    CGAL::Heat_method_3::estimate_geodesic_distances(
      mesh, dist, src, CGAL::Heat_method_3::Intrinsic_Delaunay());
  else
    CGAL::Heat_method_3::estimate_geodesic_distances(
      mesh, dist, src, CGAL::Heat_method_3::Direct());
  std::vector<double> d(m.num_vertices);
  for (std::size_t i = 0; i < m.num_vertices; ++i)
    d[i] = dist[VertexIndex(static_cast<Mesh::size_type>(i))];
  return d;
}
} // namespace meshmark
