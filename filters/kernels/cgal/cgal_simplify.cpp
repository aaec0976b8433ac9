// SPDX-License-Identifier: GPL-3.0-or-later
#include "cgal/cgal_mesh_ops.h"
#include "cgal/cgal_surface_mesh.h"

#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_ratio_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>

namespace meshmark
{
using namespace cgal;
namespace SMS = CGAL::Surface_mesh_simplification;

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

} // namespace meshmark
