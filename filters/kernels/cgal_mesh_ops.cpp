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
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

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

namespace
{
bool WriteAll(int fd, const void* data, std::size_t n)
{
  const char* p = static_cast<const char*>(data);
  while (n > 0)
  {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool ReadAll(int fd, void* data, std::size_t n)
{
  char* p = static_cast<char*>(data);
  while (n > 0)
  {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR)
      continue;
    if (r <= 0)
      return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// Runs a CGAL operation in a child process and brings its mesh back: CGAL
// 5.5's isotropic remeshing can crash (its tangential relaxation reads past
// an edge property map at a vertex whose faces have all become degenerate,
// CGAL issue 7345; dragon_vrip_res3 at edge factor 2), and a crash of the
// library must be an error of this operation, not of the program.
TriMesh RunIsolated(const std::function<TriMesh()>& op, const std::string& what)
{
  int fds[2];
  if (::pipe(fds) != 0)
    throw std::runtime_error(what + ": cannot create a pipe");
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(what + ": cannot start a process");
  }
  if (pid == 0)
  {
    ::close(fds[0]);
    int status = 1;
    try
    {
      const TriMesh m = op();
      const std::uint64_t nx = m.xyz.size(), nt = m.tri.size();
      if (WriteAll(fds[1], &nx, sizeof nx) && WriteAll(fds[1], &nt, sizeof nt) &&
          WriteAll(fds[1], m.xyz.data(), nx * sizeof(double)) &&
          WriteAll(fds[1], m.tri.data(), nt * sizeof(Index)))
        status = 0;
    }
    catch (...)
    {
      status = 2;
    }
    ::_exit(status);
  }
  ::close(fds[1]);
  TriMesh out;
  std::uint64_t nx = 0, nt = 0;
  bool ok = ReadAll(fds[0], &nx, sizeof nx) && ReadAll(fds[0], &nt, sizeof nt) && nx % 3 == 0 &&
            nt % 3 == 0 && nx < (std::uint64_t(1) << 40) && nt < (std::uint64_t(1) << 40);
  if (ok)
  {
    out.xyz.resize(static_cast<std::size_t>(nx));
    out.tri.resize(static_cast<std::size_t>(nt));
    ok = ReadAll(fds[0], out.xyz.data(), out.xyz.size() * sizeof(double)) &&
         ReadAll(fds[0], out.tri.data(), out.tri.size() * sizeof(Index));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR)
    ;
  if (WIFSIGNALED(status))
    throw std::runtime_error(what + " failed on this mesh (CGAL crashed with signal " +
                             std::to_string(WTERMSIG(status)) + ")");
  if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(what + " failed on this mesh");
  return out;
}
} // namespace

TriMesh IsotropicRemeshInProcess(const TriMeshView& mesh, double factor);

TriMesh IsotropicRemesh(const TriMeshView& mesh, double factor)
{
  return RunIsolated([&] { return IsotropicRemeshInProcess(mesh, factor); }, "isotropic remeshing");
}

TriMesh IsotropicRemeshInProcess(const TriMeshView& mesh, double factor)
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
