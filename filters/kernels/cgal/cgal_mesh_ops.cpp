// SPDX-License-Identifier: GPL-3.0-or-later
#include "cgal/cgal_mesh_ops.h"
#include "cgal/cgal_surface_mesh.h"

#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>

#include <array>
#include <vector>

namespace meshmark
{
namespace cgal
{
namespace PMP = CGAL::Polygon_mesh_processing;

Mesh ToCgal(const TriMeshView& m)
{
  std::vector<Point> pts;
  pts.reserve(m.num_vertices);
  for (std::size_t i = 0; i < m.num_vertices; ++i)
    pts.emplace_back(m.xyz[3 * i], m.xyz[3 * i + 1], m.xyz[3 * i + 2]);
  std::vector<std::array<std::size_t, 3>> faces(m.num_faces);
  for (std::size_t f = 0; f < m.num_faces; ++f)
    for (int k = 0; k < 3; ++k)
      faces[f][k] = static_cast<std::size_t>(m.tri[3 * f + k]);
  PMP::repair_polygon_soup(pts, faces);
  PMP::orient_polygon_soup(pts, faces);
  Mesh out;
  PMP::polygon_soup_to_polygon_mesh(pts, faces, out);
  if (out.number_of_faces() == 0)
    throw InputError("CGAL could not build a surface mesh from the input");
  return out;
}

TriMesh FromCgal(const Mesh& m)
{
  TriMesh out;
  std::vector<Index> id(m.number_of_vertices() + m.number_of_removed_vertices(), -1);
  for (auto v : m.vertices())
  {
    id[v.idx()] = static_cast<Index>(out.num_vertices());
    const Point& p = m.point(v);
    out.xyz.insert(out.xyz.end(), { p.x(), p.y(), p.z() });
  }
  for (auto f : m.faces())
  {
    std::vector<Index> corners;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m))
      corners.push_back(id[v.idx()]);
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
      out.tri.insert(out.tri.end(), { corners[0], corners[k], corners[k + 1] });
  }
  return out;
}
} // namespace cgal

using namespace cgal;

TriMesh Sqrt3Subdivide(const TriMeshView& mesh)
{
  Mesh m = ToCgal(mesh);
  CGAL::Subdivision_method_3::Sqrt3_subdivision(m, CGAL::parameters::number_of_iterations(1));
  return FromCgal(m);
}

double CgalApproximateHausdorff(const TriMeshView& a, const TriMeshView& b, double density)
{
  const Mesh ma = ToCgal(a), mb = ToCgal(b);
  return PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(
    ma, mb, CGAL::parameters::number_of_points_per_area_unit(density));
}
} // namespace meshmark
