# SPDX-License-Identifier: GPL-3.0-or-later
# The views of `meshmark render`, built inside ParaView with the plugin:
#   xvfb-run -a bash scripts/pvbatch.sh paraview/views/mark_views.py ORIGINAL MARKED INSPECT OUTDIR
# ORIGINAL: the mesh before marking; MARKED: the marked copy; INSPECT: its
# --inspect file. Writes OUTDIR/pv-displacement.png (the surface coloured by
# each vertex's displacement, the colour range up to the 98th percentile) and OUTDIR/pv-regions.png (StripId, BinId or SurfacePatch on a
# categorical map). Open the same pipeline in the GUI with `paraview --script=...`.
import os
import sys

from paraview.simple import *
import paraview.servermanager as sm

original, marked, inspect, out = sys.argv[1:5]
os.makedirs(out, exist_ok=True)
LoadPlugin(os.environ["MESHMARK_PARAVIEW_PLUGIN"], remote=False, ns=globals())

# The displacement of every vertex (the inspect file's DisplacementMagnitude:
# the geodesic method moves vertices within the surface, so the distance
# between the two surfaces hardly shows it), and the distance between the
# surfaces beside it in the spreadsheet (MeshMark Surface Distance).
dist = MeshMarkReader(FileName=inspect)
dist.UpdatePipeline()
values = sm.Fetch(dist).GetPointData().GetArray("DisplacementMagnitude")
v = sorted(values.GetValue(i) for i in range(values.GetNumberOfTuples()))
top = v[int(0.98 * (len(v) - 1))]
surface = MeshMarkSurfaceDistance(Reference=MeshMarkSanitize(Input=MeshMarkReader(FileName=original)),
                                  Distorted=MeshMarkSanitize(Input=MeshMarkReader(FileName=marked)))

view = CreateRenderView()
view.ViewSize = [800, 600]
view.UseColorPaletteForBackground = 0
view.Background = [1, 1, 1]
view.OrientationAxesVisibility = 0
d = Show(dist, view)
ColorBy(d, ("POINTS", "DisplacementMagnitude"))
lut = GetColorTransferFunction("DisplacementMagnitude")
lut.ApplyPreset("Jet", True)
lut.RescaleTransferFunction(0.0, top)
d.SetScalarBarVisibility(view, True)
text = Text(Text="vertex displacement (colours to the 98th percentile, above it red)")
t = Show(text, view)
t.Color = [0.1, 0.1, 0.1]
t.FontSize = 14
view.ResetCamera()
GetActiveCamera().Azimuth(60)
GetActiveCamera().Elevation(15)
view.ResetCamera()
SaveScreenshot(os.path.join(out, "pv-displacement.png"), view, ImageResolution=[800, 600])
Hide(dist, view)
Hide(text, view)

regions = MeshMarkReader(FileName=inspect)
regions.UpdatePipeline()
data = sm.Fetch(regions)
name, assoc = None, None
for n, a, fd in (("StripId", "POINTS", data.GetPointData()), ("BinId", "CELLS", data.GetCellData()),
                 ("BinId", "POINTS", data.GetPointData()),
                 ("SurfacePatch", "POINTS", data.GetPointData())):
    if fd.GetArray(n) is not None:
        name, assoc = n, a
        break
r = Show(regions, view)
if name:
    ColorBy(r, (assoc, name))
    rl = GetColorTransferFunction(name)
    rl.InterpretValuesAsCategories = 1
    rl.ApplyPreset("Brewer Qualitative Paired", True)
    arr = (data.GetPointData() if assoc == "POINTS" else data.GetCellData()).GetArray(name)
    ids = sorted(set(int(arr.GetValue(i)) for i in range(arr.GetNumberOfTuples())))
    rl.Annotations = sum(([str(i), str(i)] for i in ids), [])
    rl.IndexedColors = sum(([0.8, 0.8, 0.8] if i < 0 else
                            [[0.12, 0.47, 0.71], [1.0, 0.5, 0.05], [0.17, 0.63, 0.17], [0.84, 0.15, 0.16],
                             [0.58, 0.4, 0.74], [0.55, 0.34, 0.29], [0.89, 0.47, 0.76], [0.5, 0.5, 0.5],
                             [0.74, 0.74, 0.13], [0.09, 0.75, 0.81], [0.98, 0.6, 0.6], [0.4, 0.2, 0.6]][k % 12]
                            for k, i in enumerate(ids)), [])
view.ResetCamera()
SaveScreenshot(os.path.join(out, "pv-regions.png"), view, ImageResolution=[800, 600])
for picture in ("pv-displacement.png", "pv-regions.png"):
    if not os.path.isfile(os.path.join(out, picture)) or os.path.getsize(os.path.join(out, picture)) == 0:
        sys.exit("mark_views: %s was not written" % os.path.join(out, picture))
print("wrote", os.path.join(out, "pv-displacement.png"), "and pv-regions.png")
