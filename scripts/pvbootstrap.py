# SPDX-License-Identifier: GPL-3.0-or-later
# Runs a script under the unpacked pvpython of scripts/paraview.sh: ParaView's
# own Python modules first on sys.path (pvpython would otherwise load
# Debian's VTK 9.1 vtkmodules and crash), then the script as __main__.
import os
import runpy
import sys

site = os.environ["MESHMARK_PARAVIEW_SITE"]
sys.path = [site] + [p for p in sys.path if "dist-packages" not in p or p.startswith(site)]
script = sys.argv[1]
sys.argv = sys.argv[1:]
runpy.run_path(script, run_name="__main__")
