# SPDX-License-Identifier: GPL-3.0-or-later
# The views of `meshmark render`, built inside ParaView with the plugin, in
# the GUI or in pvbatch:
#   bash scripts/paraview-gui.sh --script paraview/views/mark_views.py ORIGINAL MARKED INSPECT OUTDIR
#   xvfb-run -a bash scripts/pvbatch.sh paraview/views/mark_views.py ORIGINAL MARKED INSPECT OUTDIR
# ORIGINAL: the mesh before marking; MARKED: the marked copy; INSPECT: its
# --inspect file. Two views side by side (in the GUI's layout): the surface
# coloured by each vertex's displacement (a perceptually uniform sequential
# map, the colour range up to the 98th percentile) and the mark's regions
# (StripId and Cho's BinId, ordered, on a sequential map; the normal bins'
# BinId or SurfacePatch on a categorical map whose neighbouring regions
# never share a colour, grey for no region); each saved as OUTDIR/pv-displacement.png and pv-regions.png.
# ParaView 5.11 passes no arguments to a GUI script: scripts/paraview-gui.sh
# puts them in MESHMARK_SCRIPT_ARGS, read here when sys.argv has none.
import json
import os
import sys

from paraview.simple import *
import paraview.servermanager as sm

args = sys.argv[1:] if len(sys.argv) >= 5 else json.loads(os.environ.get("MESHMARK_SCRIPT_ARGS", "[]"))
if len(args) < 4:
    sys.exit("usage: mark_views.py ORIGINAL MARKED INSPECT OUTDIR")
original, marked, inspect, out = args[:4]
os.makedirs(out, exist_ok=True)
if "MeshMarkReader" not in globals():
    LoadPlugin(os.environ["MESHMARK_PARAVIEW_PLUGIN"], remote=False, ns=globals())

SIZE = [1000, 750]
# The colour maps, in one place with `meshmark render`'s.
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "colour_maps.json")) as f:
    MAPS = json.load(f)
INK = MAPS["ink"]
PALETTE = MAPS["categorical"]["colours"]
NO_REGION = MAPS["none"]


def use_map(lut, which, lo, hi):
    """lut takes map `which` ("sequential", "ordered", "diverging") over [lo, hi]."""
    points = []
    for x, r, g, b in MAPS[which]["points"]:
        points += [lo + x * (hi - lo), r, g, b]
    lut.RGBPoints = points
    lut.ColorSpace = "RGB"
    lut.AutomaticRescaleRangeMode = "Never"


def reader(path):
    r = MeshMarkReader(FileName=path)
    RenameSource(os.path.basename(path), r)
    return r


def new_view():
    """The active view: in the GUI the visible one, in its layout (a view
    split off beside it at start-up hangs ParaView 5.11's GUI under Xvfb
    now and then, so both pictures are drawn there, one after the other:
    both readers stay in the pipeline browser, the regions shown last)."""
    view = GetActiveViewOrCreate("RenderView")
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 0
    return view


def titled(view, text):
    t = Text(Text=text)
    RenameSource(text.split(" (")[0], t)
    d = Show(t, view)
    d.Color = INK
    d.FontSize = 18
    d.WindowLocation = "Upper Center"


def bar(view, lut, title, unit):
    b = GetScalarBar(lut, view)
    b.Title = title
    b.ComponentTitle = unit
    b.TitleColor = INK
    b.LabelColor = INK
    b.TitleFontSize = 18
    b.LabelFontSize = 16
    b.ScalarBarLength = 0.5
    b.Visibility = 1


def frame(view):
    view.ResetCamera()
    cam = view.GetActiveCamera()
    cam.Azimuth(60)
    cam.Elevation(15)
    view.ResetCamera()
    cam.Zoom(1.25)


# 1. The displacement of every vertex (the inspect file's
# DisplacementMagnitude: the geodesic method moves vertices within the
# surface, so the distance between the two surfaces hardly shows it), and the
# distance between the surfaces beside it in the spreadsheet.
dist = reader(inspect)
dist.UpdatePipeline()
data = sm.Fetch(dist)
values = data.GetPointData().GetArray("DisplacementMagnitude")
if values is None:
    sys.exit("mark_views: %s has no DisplacementMagnitude (write it with embed --inspect)" % inspect)
v = sorted(values.GetValue(i) for i in range(values.GetNumberOfTuples()))
top = v[int(0.98 * (len(v) - 1))] or 1e-12
surface = MeshMarkSurfaceDistance(Reference=MeshMarkSanitize(Input=reader(original)),
                                  Distorted=MeshMarkSanitize(Input=reader(marked)))
RenameSource("surface distance", surface)

view = new_view()
d = Show(dist, view)
ColorBy(d, ("POINTS", "DisplacementMagnitude"))
lut = GetColorTransferFunction("DisplacementMagnitude")
use_map(lut, "sequential", 0.0, top)
bar(view, lut, "vertex displacement", "(mesh units)")
titled(view, "vertex displacement of the mark")
frame(view)
Render(view)
SaveScreenshot(os.path.join(out, "pv-displacement.png"), view, ImageResolution=SIZE,
               FontScaling="Do not scale fonts")

# 2. The mark's regions.
name, assoc = None, None
for n, a, fd in (("StripId", "POINTS", data.GetPointData()), ("BinId", "CELLS", data.GetCellData()),
                 ("BinId", "POINTS", data.GetPointData()),
                 ("SurfacePatch", "POINTS", data.GetPointData())):
    if fd.GetArray(n) is not None:
        name, assoc = n, a
        break
Hide(dist, view)
for source in list(GetSources().values()):
    if source.GetXMLName() == "TextSource":
        Hide(source, view)
HideScalarBarIfNotNeeded(lut, view)
view2 = view
regions = reader(inspect)
RenameSource(os.path.basename(inspect) + " (regions)", regions)
r = Show(regions, view2)
if name == "StripId" or (name == "BinId" and assoc == "POINTS"):
    # Strips are ordered along the geodesic distance, Cho's bins along the
    # vertex norm: a sequential map.
    ColorBy(r, (assoc, name))
    rl = GetColorTransferFunction(name)
    arr = data.GetPointData().GetArray(name)
    ids = [int(arr.GetValue(i)) for i in range(arr.GetNumberOfTuples())]
    use_map(rl, "ordered", 0.0, float(max(max(ids), 1)))
    rl.UseBelowRangeColor = 1
    rl.BelowRangeColor = NO_REGION
    bar(view2, rl, "strip" if name == "StripId" else "bin", "(ordered; grey: none)")
    GetScalarBar(rl, view2).RangeLabelFormat = "%.0f"
    titled(view2, "the mark's iso-geodesic strips" if name == "StripId" else
           "the mark's vertex-norm bins (by distance from the centre)")
elif name:
    # Unordered regions: a colouring of their adjacency graph, so that
    # neighbouring regions never share a colour; grey is no region.
    arr = (data.GetPointData() if assoc == "POINTS" else data.GetCellData()).GetArray(name)
    region = [int(arr.GetValue(i)) for i in range(arr.GetNumberOfTuples())]
    neighbours = {}
    by_point = {}
    for c in range(data.GetNumberOfCells()):
        pts = data.GetCell(c).GetPointIds()
        ids = [pts.GetId(k) for k in range(pts.GetNumberOfIds())]
        if assoc == "POINTS":
            seen = {region[p] for p in ids if region[p] >= 0}
        else:
            seen = {region[c]} if region[c] >= 0 else set()
            for p in ids:
                by_point.setdefault(p, set()).update(seen)
        for a in seen:
            neighbours.setdefault(a, set()).update(seen - {a})
    for touching in by_point.values():
        for a in touching:
            neighbours.setdefault(a, set()).update(touching - {a})
    colour = {}  # greedy, most-connected first
    for a in sorted(neighbours, key=lambda k: (-len(neighbours[k]), k)):
        used = {colour[b] for b in neighbours[a] if b in colour}
        colour[a] = next(k for k in range(len(neighbours) + 1) if k not in used)
    rgb = [NO_REGION if g < 0 else PALETTE[colour.get(g, 0) % len(PALETTE)] for g in region]
    # The colours themselves on a copy of the regions, shown directly
    # (no colour map: no categories, no annotations to compute).
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    coloured = vtkPolyData()
    coloured.ShallowCopy(data)
    c = vtkUnsignedCharArray()
    c.SetName("RegionColour")
    c.SetNumberOfComponents(3)
    c.SetNumberOfTuples(len(rgb))
    for i, col in enumerate(rgb):
        c.SetTuple3(i, *(round(255 * x) for x in col))
    (coloured.GetPointData() if assoc == "POINTS" else coloured.GetCellData()).AddArray(c)
    producer = PVTrivialProducer()
    producer.GetClientSideObject().SetOutput(coloured)
    RenameSource("region colours", producer)
    Hide(regions, view2)
    r = Show(producer, view2)
    ColorBy(r, (assoc, "RegionColour"))
    r.MapScalars = 0
    titled(view2, "the mark's regions (%s: %d)" % (name, len(neighbours)))
    needed = max(colour.values(), default=0) + 1
    legend = Text(Text=("%d colours: neighbouring regions differ" % needed if needed <= len(PALETTE) else
                        "%d colours needed, the palette's %d repeat" % (needed, len(PALETTE)))
                  + "\ngrey: no region")
    RenameSource("legend", legend)
    ld = Show(legend, view2)
    ld.Color = INK
    ld.FontSize = 16
    ld.WindowLocation = "Lower Right Corner"
else:
    titled(view2, "no region array in %s" % os.path.basename(inspect))
frame(view2)
Render(view2)
SaveScreenshot(os.path.join(out, "pv-regions.png"), view2, ImageResolution=SIZE,
               FontScaling="Do not scale fonts")
for picture in ("pv-displacement.png", "pv-regions.png"):
    if not os.path.isfile(os.path.join(out, picture)) or os.path.getsize(os.path.join(out, picture)) == 0:
        sys.exit("mark_views: %s was not written" % os.path.join(out, picture))
print("wrote", os.path.join(out, "pv-displacement.png"), "and pv-regions.png")
