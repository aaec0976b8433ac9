# SPDX-License-Identifier: GPL-3.0-or-later
# Runs a script inside the ParaView GUI for a test (scripts/paraview-gui.sh
# --test): the script given in MESHMARK_GUI_SCRIPT as __main__, then the
# application ends with the script's status (0, or 1 after an exception,
# its traceback on stderr), since ParaView 5.11's GUI runs a --script and
# then waits for its user.
import os
import runpy
import sys
import traceback

script = os.environ["MESHMARK_GUI_SCRIPT"]
status = 0
try:
    sys.argv = [script]
    runpy.run_path(script, run_name="__main__")
except SystemExit as e:
    status = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    if e.code not in (None, 0):
        sys.stderr.write("%s\n" % e.code)
except Exception:
    traceback.print_exc()
    status = 1
sys.stderr.flush()
sys.stdout.flush()
os._exit(status)
