#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# bash scripts/pvpython.sh SCRIPT.py [ARGS]: ParaView 5.11's pvpython with
# what the MeshMark plugin needs on Debian 12 (scripts/paraview.sh builds
# both); MESHMARK_PARAVIEW_PLUGIN holds the plugin's path, for
# LoadPlugin(os.environ['MESHMARK_PARAVIEW_PLUGIN'], remote=False, ns=globals()).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tool=pvpython
if [ "${1:-}" = --pvbatch ]; then tool=pvbatch; shift; fi
pv=$here/build-paraview/pv
plugin=$here/build-paraview/build/lib/meshmark-paraview/MeshMark/MeshMark.so
[ -f "$plugin" ] || { echo "pvpython.sh: no plugin at $plugin (run scripts/paraview.sh)" >&2; exit 3; }
[ $# -ge 1 ] || { echo "usage: $0 SCRIPT.py [ARGS]" >&2; exit 2; }
export MESHMARK_PARAVIEW_PLUGIN=$plugin
export MESHMARK_PARAVIEW_SITE=$pv/usr/lib/python3/dist-packages
if [ $tool = pvbatch ]; then
  exec /usr/bin/pvbatch "$here/scripts/pvbootstrap.py" "$@"
fi
exec "$pv/usr/bin/pvpython3.11" "$here/scripts/pvbootstrap.py" "$@"
