#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the ParaView 5.11 plugin (paraview/) against Debian's ParaView.
# Debian's python3-paraview, which holds pvpython's Python side and files
# ParaView's CMake config refers to, conflicts with python3-vtk9 (needed by
# libvtk9-dev): it is unpacked into build-paraview/pv instead of installed,
# and a copy of ParaView's CMake config is pointed at it.
# Needs the packages scripts/setup.sh installs and the command built.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
root=$PWD/build-paraview
pv=$root/pv
if [ ! -x "$pv/usr/bin/pvpython3.11" ]; then
  echo "paraview: unpacking python3-paraview into $pv" >&2
  rm -rf "$pv" && mkdir -p "$pv"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
  (cd "$root" && apt-get download python3-paraview 2>/dev/null) ||
    { $SUDO apt-get update -q && (cd "$root" && apt-get download python3-paraview 2>/dev/null); }
  dpkg-deb -x "$root"/python3-paraview_*.deb "$pv"
  rm -f "$root"/python3-paraview_*.deb
fi
cfg=$root/cmake/paraview-5.11
if [ ! -f "$cfg/.patched" ]; then
  echo "paraview: writing ParaView's CMake config for the unpacked Python side" >&2
  rm -rf "$cfg" && mkdir -p "$root/cmake"
  cp -rL /usr/lib/x86_64-linux-gnu/cmake/paraview-5.11 "$cfg"
  find "$cfg" -name '*.cmake' -print0 | xargs -0 sed -i \
    -e "s#\${_IMPORT_PREFIX}/lib/python3/dist-packages#$pv/usr/lib/python3/dist-packages#g" \
    -e "s#\${_vtk_module_import_prefix}/lib/x86_64-linux-gnu/vtk/hierarchy#$pv/usr/lib/x86_64-linux-gnu/vtk/hierarchy#g" \
    -e "s#\${_IMPORT_PREFIX}/lib/x86_64-linux-gnu/vtk/hierarchy#$pv/usr/lib/x86_64-linux-gnu/vtk/hierarchy#g" \
    -e "s#\${_IMPORT_PREFIX}#/usr#g" \
    -e "s#\${_vtk_module_import_prefix}#/usr#g" \
    -e "s#\${PACKAGE_PREFIX_DIR}#/usr#g" \
    -e "s#/usr/bin/pvpython#$pv/usr/bin/pvpython#g"
  touch "$cfg/.patched"
fi
echo "paraview: building the plugin (Release)" >&2
cmake -S paraview -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DParaView_DIR="$cfg" \
  -DMESHMARK_COMMAND="$PWD/build/bin/meshmark" >"$root/configure.log" 2>&1 ||
  { tail -40 "$root/configure.log" >&2; exit 1; }
cmake --build "$root/build" -j2
