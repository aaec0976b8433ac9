// SPDX-License-Identifier: GPL-3.0-or-later
#include "cgal_mesh_ops.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_ratio_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <array>
#include <cmath>

namespace meshmark
{
namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

// Builds a CGAL surface mesh; the soup is repaired and oriented first so
// that meshes with non-manifold spots still convert (CGAL duplicates such
// vertices).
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
} // namespace

TriMesh LindstromTurkSimplify(const TriMeshView& mesh, double percent)
{
  Mesh m = ToCgal(mesh);
  // CGAL 5.5 stops on an edge count; on a triangle mesh the face count
  // falls in the same ratio (F = 2E/3 for closed meshes, nearly so for open).
  SMS::Count_ratio_stop_predicate<Mesh> stop(std::max(1e-3, 1.0 - percent / 100.0));
  SMS::edge_collapse(m,
    stop,
    CGAL::parameters::get_cost(SMS::LindstromTurk_cost<Mesh>())
      .get_placement(SMS::LindstromTurk_placement<Mesh>()));
  m.collect_garbage();
  return FromCgal(m);
}

TriMesh Sqrt3Subdivide(const TriMeshView& mesh)
{
  Mesh m = ToCgal(mesh);
  CGAL::Subdivision_method_3::Sqrt3_subdivision(m, CGAL::parameters::number_of_iterations(1));
  return FromCgal(m);
}

TriMesh IsotropicRemesh(const TriMeshView& mesh, double factor)
{
  Mesh m = ToCgal(mesh);
  double total = 0;
  std::size_t n = 0;
  for (auto e : m.edges())
  {
    total += std::sqrt(
      CGAL::squared_distance(m.point(m.source(m.halfedge(e))), m.point(m.target(m.halfedge(e)))));
    ++n;
  }
  const double target = factor * total / static_cast<double>(std::max<std::size_t>(n, 1));
  PMP::isotropic_remeshing(
    faces(m), target, m, CGAL::parameters::number_of_iterations(3).protect_constraints(false));
  m.collect_garbage();
  return FromCgal(m);
}

double CgalApproximateHausdorff(const TriMeshView& a, const TriMeshView& b, double density)
{
  const Mesh ma = ToCgal(a), mb = ToCgal(b);
  return PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(
    ma, mb, CGAL::parameters::number_of_points_per_area_unit(density));
}
} // namespace meshmark
