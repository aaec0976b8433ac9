#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The installed package as another project uses it: cmake --install into a
# temporary prefix, then configure tests/consumer against it with
# find_package(MeshMark), build it and run a geodesic embedding through it.
#   tests/install_consumer.sh BUILD_DIR MESH
set -euo pipefail
build=$1
mesh=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
# What the package holds: the command, the libraries, the headers, the
# CMake package; no header that speaks the kernels' types.
test -x "$work/prefix/bin/meshmark"
test -f "$work/prefix/lib/cmake/MeshMark/MeshMarkConfig.cmake"
test -f "$work/prefix/include/meshmark/vtkGeodesicEmbed.h"
for h in mesh_types.h polydata_access.h smp_parallel.h pipeline.h; do
  if find "$work/prefix/include" -name "$h" | grep -q .; then
    echo "FAIL: $h is installed" >&2
    exit 1
  fi
done
if grep -rlE '#include [<"](mesh_types|Eigen/|CGAL/|nlohmann/)' "$work/prefix/include" | grep -q .; then
  echo "FAIL: an installed header includes kernel, Eigen, CGAL or nlohmann headers" >&2
  exit 1
fi
"$work/prefix/bin/meshmark" --version
cmake -S "$here/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" -j2 >"$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/consumer" "$mesh"
echo "PASS: find_package(MeshMark) consumer"
