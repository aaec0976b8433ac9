#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The ParaView 5.11 GUI with the MeshMark plugin loaded and ParaView's
# Python modules found (scripts/paraview.sh builds both; Debian's paraview
# lacks its python3-paraview, which conflicts with python3-vtk9):
#   bash scripts/paraview-gui.sh [DATA...]                 the GUI, files opened
#   bash scripts/paraview-gui.sh --script FILE.py [ARGS...] the GUI running a script
#   bash scripts/paraview-gui.sh --test FILE.py [ARGS...]   the same, then exit (tests)
# ParaView 5.11 passes no arguments to a script: ARGS reach it as a JSON list
# in MESHMARK_SCRIPT_ARGS (mark_views.py reads them there). Without a
# display, run it under xvfb-run -a.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
pv=$here/build-paraview/pv
plugin=$here/build-paraview/build/lib/meshmark-paraview/MeshMark/MeshMark.so
[ -f "$plugin" ] || { echo "paraview-gui.sh: no plugin at $plugin (run scripts/paraview.sh)" >&2; exit 3; }
export PYTHONPATH=$pv/usr/lib/python3/dist-packages${PYTHONPATH:+:$PYTHONPATH}
export PV_PLUGIN_PATH=$(dirname "$plugin")
export MESHMARK_PARAVIEW_PLUGIN=$plugin
export MESHMARK_PARAVIEW_SITE=$pv/usr/lib/python3/dist-packages
mode=
case "${1:-}" in
  --script | --test)
    mode=$1
    [ $# -ge 2 ] || { echo "usage: $0 $1 FILE.py [ARGS...]" >&2; exit 2; }
    script=$(realpath "$2")
    [ -f "$script" ] || { echo "paraview-gui.sh: no script $2" >&2; exit 2; }
    shift 2
    MESHMARK_SCRIPT_ARGS=$(/usr/bin/python3 -c 'import json, sys; print(json.dumps(sys.argv[1:]))' "$@")
    export MESHMARK_SCRIPT_ARGS
    ;;
esac
case "$mode" in
  --script) exec /usr/bin/paraview --plugins=MeshMark --script="$script" ;;
  --test)
    export MESHMARK_GUI_SCRIPT=$script
    exec /usr/bin/paraview --plugins=MeshMark --script="$here/scripts/pvguitest.py"
    ;;
  *) exec /usr/bin/paraview --plugins=MeshMark "$@" ;;
esac
