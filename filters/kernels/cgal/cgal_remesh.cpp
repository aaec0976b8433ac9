// SPDX-License-Identifier: GPL-3.0-or-later
#include "cgal/cgal_mesh_ops.h"
#include "cgal/cgal_surface_mesh.h"

#include <CGAL/Polygon_mesh_processing/remesh.h>

#include <algorithm>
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
using namespace cgal;
namespace PMP = CGAL::Polygon_mesh_processing;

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

} // namespace meshmark
