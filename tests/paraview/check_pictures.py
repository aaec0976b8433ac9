# SPDX-License-Identifier: GPL-3.0-or-later
# Checks pictures of marks by their pixels (Debian's python3 and vtk):
#   check_pictures.py PICTURE.png...
# Each must show the mesh in colour (at least 2 % of the pixels saturated
# colour, on a white background) and text: a title (dark grey pixels in the
# top 8 % of the rows) and a colour bar's labels (dark grey pixels in the
# right 12 % of the columns). A black, empty or garbage picture fails.
import sys

from vtkmodules.vtkIOImage import vtkPNGReader

failures = 0
for path in sys.argv[1:]:
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    a = img.GetPointData().GetScalars()
    nc = a.GetNumberOfComponents() if a else 0
    if w * h < 10000 or nc < 3:
        print("FAIL: %s: %dx%d pixels, %d components" % (path, w, h, nc))
        failures += 1
        continue
    coloured = white = 0
    title = labels = 0
    for y in range(h):
        for x in range(w):
            p = a.GetTuple(y * w + x)
            r_, g, b = p[0] / 255, p[1] / 255, p[2] / 255
            hi, lo = max(r_, g, b), min(r_, g, b)
            if hi - lo > 0.25:
                coloured += 1
            elif lo > 0.97:
                white += 1
            elif hi - lo < 0.06 and 0.05 < hi < 0.6:
                # VTK images run bottom-up: the top rows have the largest y.
                if y >= 0.92 * h:
                    title += 1
                if x >= 0.88 * w:
                    labels += 1
    n = w * h
    ok = coloured >= 0.02 * n and white >= 0.2 * n and title >= 30 and labels >= 30
    print("%s %s: %dx%d, %.1f %% colour, %.1f %% white, %d title and %d label pixels"
          % ("ok:" if ok else "FAIL:", path, w, h, 100.0 * coloured / n, 100.0 * white / n, title, labels))
    failures += 0 if ok else 1
sys.exit(1 if failures else 0)
