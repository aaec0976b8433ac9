#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Attacks made by another tool (Open3D, Debian's python3-open3d), not by
MeshMark's own attack code: an independent check of the marks' robustness.

    experiments/independent_attack.py IN OUT ATTACK[:LEVEL] [--seed S]

IN and OUT: PLY, OFF, OBJ or STL (OUT's extension decides). ATTACK:
  qem:P        Open3D's quadric decimation, P % of the triangles removed
  cluster:V    Open3D's vertex clustering, voxels of V % of the bbox diagonal
  laplace:N    Open3D's Laplacian smoothing, N iterations (lambda 0.5)
  taubin:N     Open3D's Taubin smoothing, N iterations
  noise:A      Gaussian noise, sigma A % of the bounding-box diagonal
  crop:P       removes the P % of the vertices beyond an axis-aligned box
               face (a random axis and side), with Open3D's crop
  loop         one Loop subdivision (Open3D)
  midpoint     one midpoint subdivision (Open3D)
  turn         a random rotation, translation and uniform scale
  mlremesh:F   MeshLab's isotropic explicit remeshing (Debian's meshlab:
               meshlabserver under xvfb-run), 3 iterations, target edge
               length F times the mean edge length
Exit 0 when OUT was written.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np
import open3d as o3d


MLX = """<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Remeshing: Isotropic Explicit Remeshing">
  <Param type="RichInt" value="3" name="Iterations"/>
  <Param type="RichBool" value="false" name="Adaptive"/>
  <Param type="RichBool" value="false" name="SelectedOnly"/>
  <Param type="RichAbsPerc" value="{target}" min="0" max="{target10}" name="TargetLen"/>
  <Param type="RichFloat" value="30" name="FeatureDeg"/>
  <Param type="RichBool" value="false" name="CheckSurfDist"/>
  <Param type="RichAbsPerc" value="{target}" min="0" max="{target10}" name="MaxSurfDist"/>
  <Param type="RichBool" value="true" name="SplitFlag"/>
  <Param type="RichBool" value="true" name="CollapseFlag"/>
  <Param type="RichBool" value="true" name="SwapFlag"/>
  <Param type="RichBool" value="true" name="SmoothFlag"/>
  <Param type="RichBool" value="true" name="ReprojectFlag"/>
 </filter>
</FilterScript>
"""


def meshlab_remesh(m, target):
    """MeshLab's isotropic explicit remeshing of m at this edge length."""
    with tempfile.TemporaryDirectory() as d:
        src, dst, mlx = (os.path.join(d, n) for n in ("in.ply", "out.ply", "remesh.mlx"))
        o3d.io.write_triangle_mesh(src, m, write_ascii=False)
        with open(mlx, "w") as f:
            f.write(MLX.format(target=repr(target), target10=repr(10 * target)))
        r = subprocess.run(["xvfb-run", "-a", "meshlabserver", "-i", src, "-o", dst, "-s", mlx],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=1800)
        if r.returncode != 0 or not os.path.exists(dst):
            raise RuntimeError("meshlabserver failed: " + r.stderr.decode(errors="replace")[-300:])
        return o3d.io.read_triangle_mesh(dst)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("attack")
    ap.add_argument("--seed", type=int, default=1)
    o = ap.parse_args()
    rng = np.random.default_rng(o.seed)
    m = o3d.io.read_triangle_mesh(o.input)
    if len(m.triangles) == 0:
        print(f"independent_attack: {o.input}: no triangles read", file=sys.stderr)
        return 3
    name, _, level = o.attack.partition(":")
    v = np.asarray(m.vertices)
    diag = float(np.linalg.norm(v.max(0) - v.min(0)))
    if name == "qem":
        target = int(round(len(m.triangles) * (1 - float(level) / 100)))
        m = m.simplify_quadric_decimation(target_number_of_triangles=target)
    elif name == "cluster":
        m = m.simplify_vertex_clustering(voxel_size=diag * float(level) / 100)
    elif name == "laplace":
        m = m.filter_smooth_laplacian(number_of_iterations=int(level), lambda_filter=0.5)
    elif name == "taubin":
        m = m.filter_smooth_taubin(number_of_iterations=int(level))
    elif name == "noise":
        v = v + rng.normal(0, diag * float(level) / 100, v.shape)
        m.vertices = o3d.utility.Vector3dVector(v)
    elif name == "crop":
        axis = int(rng.integers(3))
        side = int(rng.integers(2))
        cut = np.quantile(v[:, axis], float(level) / 100 if side == 0 else 1 - float(level) / 100)
        lo, hi = v.min(0) - 1, v.max(0) + 1
        if side == 0:
            lo[axis] = cut
        else:
            hi[axis] = cut
        m = m.crop(o3d.geometry.AxisAlignedBoundingBox(lo, hi))
    elif name == "loop":
        m = m.subdivide_loop(number_of_iterations=1)
    elif name == "midpoint":
        m = m.subdivide_midpoint(number_of_iterations=1)
    elif name == "mlremesh":
        t = np.asarray(m.triangles)
        edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
        mean_edge = float(np.linalg.norm(v[edges[:, 0]] - v[edges[:, 1]], axis=1).mean())
        m = meshlab_remesh(m, float(level) * mean_edge)
    elif name == "turn":
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        r = o3d.geometry.get_rotation_matrix_from_quaternion(q)
        m.rotate(r, center=(0, 0, 0))
        m.scale(float(np.exp(rng.uniform(np.log(0.2), np.log(5)))), center=(0, 0, 0))
        m.translate(rng.uniform(-1, 1, 3) * diag)
    else:
        print(f"independent_attack: unknown attack '{name}'", file=sys.stderr)
        return 2
    m.remove_unreferenced_vertices()
    if len(m.triangles) == 0:
        print("independent_attack: the attack left no triangles", file=sys.stderr)
        return 1
    if not o3d.io.write_triangle_mesh(o.output, m, write_ascii=False, compressed=False,
                                      write_vertex_normals=False, write_vertex_colors=False):
        print(f"independent_attack: {o.output}: not written", file=sys.stderr)
        return 4
    return 0


if __name__ == "__main__":
    sys.exit(main())
