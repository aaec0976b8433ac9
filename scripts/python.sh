#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds `import meshmark` (python/: the filters as shared libraries wrapped
# for Debian's python3-vtk9) into build-python/. Afterwards:
#   PYTHONPATH=$(bash scripts/python.sh --path) /usr/bin/python3 -c "import vtk, meshmark"
#   cmake --install build-python/build --prefix /usr/local   # then plain /usr/bin/python3
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$PWD/build-python
# The modules' build directories lie beside the build's, as the source's
# lie beside python/ (vtk_module_build places them by the relative path).
build=$root/build
if [ "${1:-}" = "--path" ]; then
  ls -d "$build"/lib/python3*/dist-packages 2>/dev/null | head -n 1
  exit 0
fi
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
if [ ! -f "$build/CMakeCache.txt" ]; then
  mkdir -p "$root"
  cmake -S python -B "$build" -DCMAKE_BUILD_TYPE=Release > "$root/configure.log" 2>&1 ||
    { cat "$root/configure.log" >&2; exit 1; }
fi
cmake --build "$build" -j"${MESHMARK_JOBS:-2}"
