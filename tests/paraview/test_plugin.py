# SPDX-License-Identifier: GPL-3.0-or-later
# The ParaView plugin under pvpython (bash scripts/pvpython.sh THIS MESHMARK MESH WORKDIR):
# - every stage is a proxy labelled "MeshMark ...", and every property's
#   default, domain and documentation are its stage description's;
# - for every method, the plugin's embedding with every property at its
#   default gives the same points as `meshmark embed` without options;
# - the key, given as a key file, lands neither in a saved state nor in a
#   Python trace (raw, hex or base64).
import base64
import os
import subprocess
import sys

from paraview.simple import *
import paraview.servermanager as sm

meshmark, mesh, work = sys.argv[1], sys.argv[2], sys.argv[3]
LoadPlugin(os.environ["MESHMARK_PARAVIEW_PLUGIN"], remote=False, ns=globals())
failures = []


def fail(what):
    failures.append(what)
    print("FAIL:", what)


# A random key of 32 bytes, in a file.
key = os.urandom(32)
while b"\n" in key[-1:]:
    key = os.urandom(32)
key_file = os.path.join(work, "key.bin")
with open(key_file, "wb") as f:
    f.write(key)

# 1. Defaults: each proxy property's default against the stage description
# it was generated from (`meshmark stages --json`); test_descriptions checks
# each description's default against the VTK object's Get*() after New().
import json

stages = json.loads(subprocess.run([meshmark, "stages", "--json"], check=True,
                                   capture_output=True).stdout)["stages"]
checked = 0
proxies = 0
for st in stages:
    if not st["outputs"]:
        continue  # writers are not proxies
    name = st["label"].replace(" ", "")  # pvpython names a proxy by its label
    if name not in globals():
        fail("no proxy %s for stage %s" % (name, st["type"]))
        continue
    src = MeshMarkReader(FileName=mesh)
    if not st["inputs"]:
        p = src
    elif len(st["inputs"]) == 2 and not st["inputs"][1]["optional"]:
        p = globals()[name](**{st["inputs"][0]["name"]: src, st["inputs"][1]["name"]: src})
    else:
        p = globals()[name](Input=src)
    proxies += 1
    if p.GetXMLLabel() != st["label"] or not p.GetXMLLabel().startswith("MeshMark "):
        fail("%s: label %r, described %r" % (name, p.GetXMLLabel(), st["label"]))
    for par in st["params"]:
        if par["type"] == "secret" or par["name"] == "file":
            continue
        prop = p.GetProperty(par["property"])
        if prop is None:
            fail("%s: no property %s (%s)" % (name, par["property"], par["name"]))
            continue
        got = p.GetPropertyValue(par["property"])
        if par["type"] == "choice":
            got = str(p.GetProperty(par["property"]).SMProperty.GetElement(0)) \
                if hasattr(p.GetProperty(par["property"]).SMProperty, "GetElement") else str(got)
        if isinstance(got, (list, tuple)):
            got = got[0] if len(got) else ""
        want = par.get("default", "")
        t = par["type"]
        if t == "boolean":
            same = int(got) == (1 if want == "true" else 0)
        elif t == "choice":
            same = got == want or (got.isdigit() and par["choices"][int(got)] == want)
        elif t in ("integer", "number"):
            same = float(got) == float(want or 0)
        else:
            same = (got or "") == want
        checked += 1
        if not same:
            fail("%s.%s: proxy default %r, described %r" % (name, par["property"], got, want))
        if not prop.SMProperty.GetDocumentation():
            fail("%s.%s: no documentation" % (name, par["property"]))
    if p is not src:
        Delete(p)
    Delete(src)
print("proxies: %d, defaults compared: %d" % (proxies, checked))
if proxies < 29 or checked < 100:
    fail("only %d proxies and %d defaults compared" % (proxies, checked))


def points(algo, time=None):
    if time is None:
        algo.UpdatePipeline()
    else:
        algo.UpdatePipeline(time)
    data = sm.Fetch(algo)
    pts = data.GetPoints()
    return [pts.GetPoint(i) for i in range(pts.GetNumberOfPoints())]


# 2. Every method (as `meshmark methods --json` lists them): the plugin's
# embedding against the command's.
described = json.loads(subprocess.run([meshmark, "methods", "--json"], check=True,
                                      capture_output=True, text=True).stdout)["methods"]
for d in described:
    cli = d["name"]
    m = "".join(part.capitalize() for part in cli.split("-"))  # the proxy: MeshMark<M>Embed
    private = d["needs_record"]
    out = os.path.join(work, cli + ".vtp")
    args = [meshmark, "embed", "--method", cli, "--key-file", key_file, "--payload",
            "0123456789abcdef", "-i", mesh, "-o", out, "-q"]
    if private:
        args += ["--record", os.path.join(work, "cli-record.json")]
    subprocess.run(args, check=True)
    reader = MeshMarkReader(FileName=mesh)
    clean = MeshMarkSanitize(Input=reader)
    kw = {"Input": clean, "KeyFile": key_file, "PayloadHex": "0123456789abcdef"}
    if private:
        kw["RecordFile"] = os.path.join(work, "pv-record.json")
    embed = globals()["MeshMark" + m + "Embed"](**kw)
    got = points(embed)
    want = points(MeshMarkReader(FileName=out))
    if len(got) != len(want) or any(a != b for a, b in zip(got, want)):
        diff = sum(1 for a, b in zip(got, want) if a != b)
        fail("%s: plugin points differ from meshmark embed's (%d of %d)" % (cli, diff, len(want)))
    else:
        print("%s: %d points identical to meshmark embed" % (cli, len(got)))

# 3. Embed, attack (simplify 50 % + a similarity) and extract in ParaView:
# the results are field data of the extraction, the BER against the
# expected payload among them.
def field(algo, name):
    algo.UpdatePipeline()
    a = sm.Fetch(algo).GetFieldData().GetAbstractArray(name)
    return None if a is None else a.GetVariantValue(0).ToDouble() if a.GetNumberOfComponents() == 1 else a


# A fixed key (the BER varies with the key: a test must not draw it), and
# strengths that carry the mark through the chain (the defaults are the
# papers' and weaker: BER 0.14 and 0.13 on camel through the command too).
chain_key = os.path.join(work, "chain.key")
with open(chain_key, "w") as f:
    f.write("paraview chain key")
for m, extra, emb in (("GeodesicVar", {}, {"Strength": 0.7}),
                      ("NormalBins", {"RecordFile": os.path.join(work, "chain-record.json")},
                       {"Strength": 0.8, "MeanCost": 1})):
    reader = MeshMarkReader(FileName=mesh)
    marked = globals()["MeshMark" + m + "Embed"](Input=MeshMarkSanitize(Input=reader), KeyFile=chain_key,
                                                 PayloadHex="fedcba9876543210", **extra, **emb)
    attacked = MeshMarkSimilarityAttack(Input=MeshMarkSimplifyAttack(Input=marked, Percent=50), Seed=3)
    x = globals()["MeshMark" + m + "Extract"](Input=attacked, KeyFile=chain_key,
                                              ExpectedPayloadHex="fedcba9876543210", **extra)
    if m == "GeodesicVar":
        x.Strength = 0.7
    ber = field(x, "ExtractedBER")
    print("%s after simplify 50 %% + similarity: BER %s" % (m, ber))
    if ber is None or ber > 0.05:
        fail("%s: BER %s after simplify 50 %% + similarity" % (m, ber))
    if m == "NormalBins" and field(x, "RegistrationResidualPercent") is None:
        fail("no registration figures in the normal bins' field data")

# 4. A seeded attack in ParaView is the command's.
cmd_out = os.path.join(work, "noise7.vtp")
subprocess.run([meshmark, "attack", "noise:0.1", "--seed", "7", "-i", mesh, "-o", cmd_out, "-q"], check=True)
noisy = MeshMarkNoiseAttack(Input=MeshMarkSanitize(Input=MeshMarkReader(FileName=mesh)), Amplitude=0.1, Seed=7)
if points(noisy) != points(MeshMarkReader(FileName=cmd_out)):
    fail("noise with seed 7 differs from meshmark attack noise:0.1 --seed 7")
else:
    print("noise seed 7: identical to meshmark attack")

# 5. Attack levels as a time series: the noise levels of a bench cell,
# scrubbed in ParaView, give the bench's BERs for that cell (the bench
# reads the cell's key from "key_file" and records each attack's seed).
import json as _json

levels = ["0.05", "0.10", "0.30", "0.50"]
cfg = os.path.join(work, "series.json")
with open(cfg, "w") as f:
    _json.dump({"name": "paraview-series", "seed": 11, "trials": 1, "bits": 64, "samples": 20000,
                "mesh_dir": os.path.dirname(mesh), "meshes": [os.path.basename(mesh)],
                "methods": ["geodesic-var"], "key_file": chain_key,
                "operating_points": [{"name": "geometric", "metric": "mrms", "target": 0.02}],
                "attacks": [{"name": "noise", "levels": levels}]}, f)
subprocess.run([meshmark, "bench", cfg, "--out", os.path.join(work, "series"), "-q"], check=True)
with open(os.path.join(work, "series", "results.json")) as f:
    cell = _json.load(f)["cells"][0]
rows = [r for r in cell["attacks"] if r["attack"] == "noise"]
reader = MeshMarkReader(FileName=mesh)
marked = MeshMarkGeodesicVarEmbed(Input=MeshMarkSanitize(Input=reader), KeyFile=chain_key,
                                  PayloadHex=cell["payload"], Strength=cell["strength"])
noisy = MeshMarkNoiseAttack(Input=marked, LevelSeries=" ".join(levels),
                            SeedSeries=" ".join(str(r["seed"]) for r in rows))
x = MeshMarkGeodesicVarExtract(Input=noisy, KeyFile=chain_key, Strength=cell["strength"],
                               ExpectedPayloadHex=cell["payload"])
# The time values are the levels themselves (the time toolbar shows the
# amplitude), and the output's field data names the level shown.
times = [float(v) for v in levels]
if list(noisy.TimestepValues) != times:
    fail("the noise levels are not the time values: %s" % list(noisy.TimestepValues))
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
got = []
for k, r in enumerate(rows):
    scene.AnimationTime = times[k]
    x.UpdatePipeline(times[k])
    ber = field(x, "ExtractedBER")
    got.append(ber)
    if ber is None or abs(ber - r["ber"]) > 1e-12:
        fail("noise %s (time %s): BER %s in ParaView, %s in the bench" % (r["level"], times[k], ber, r["ber"]))
    noisy.UpdatePipeline(times[k])
    shown = sm.Fetch(noisy).GetFieldData().GetArray("AttackLevel")
    if shown is None or shown.GetValue(0) != times[k]:
        fail("time %s: the AttackLevel field array is %s" % (times[k], shown and shown.GetValue(0)))
print("noise levels %s scrubbed: BER %s, bench %s" % (levels, got, [r["ber"] for r in rows]))
# The steps are different levels, not one level four times.
if points(noisy, times[3]) == points(noisy, times[0]):
    fail("the first and last times of the noise series give the same points")

# Simplification levels too: step k of the series is the attack at the k-th level.
src = MeshMarkSanitize(Input=MeshMarkReader(FileName=mesh))
series = MeshMarkSimplifyAttack(Input=src, LevelSeries="10 30 50 70")
counts = []
for k, pct in enumerate([10, 30, 50, 70]):
    got = points(series, float(pct))
    want = points(MeshMarkSimplifyAttack(Input=src, Percent=pct))
    counts.append(len(got))
    if got != want:
        fail("simplify series at time %d differs from simplify %d %%" % (pct, pct))
print("simplify series: %s vertices at 10/30/50/70 %%" % counts)

# 6. The key in neither a state file nor a trace.
state = os.path.join(work, "state.pvsm")
SaveState(state)
with open(state, "rb") as f:
    text = f.read()
for form, needle in (("raw", key), ("hex", key.hex().encode()), ("HEX", key.hex().upper().encode()),
                     ("base64", base64.b64encode(key)), ("base64url", base64.urlsafe_b64encode(key))):
    if needle in text:
        fail("the key (%s) is in the saved state" % form)
if key_file.encode() not in text:
    fail("the state does not name the key file")
from paraview import smtrace

smtrace.start_trace()
r = MeshMarkReader(FileName=mesh)
e = MeshMarkGeodesicVarEmbed(Input=MeshMarkSanitize(Input=r), KeyFile=key_file, PayloadHex="00ff00ff00ff00ff")
e.UpdatePipeline()
trace = smtrace.stop_trace().encode()
for form, needle in (("raw", key), ("hex", key.hex().encode()), ("base64", base64.b64encode(key))):
    if needle in trace:
        fail("the key (%s) is in the trace" % form)
print("state and trace checked: %d and %d bytes" % (len(text), len(trace)))

# 7. A glTF scene (an instanced mesh under a node hierarchy) and a 3MF
# build through the MeshMark Reader: the points the command reads.
here = os.path.dirname(os.path.abspath(__file__))
for ext, maker in (("glb", "make_gltf.py"), ("3mf", "make_3mf.py")):
    asset = os.path.join(work, "asset." + ext)
    subprocess.run(["python3", os.path.join(here, "..", "cli", maker), mesh, mesh, asset], check=True)
    flat = os.path.join(work, "asset-%s.vtp" % ext)
    pipe = os.path.join(work, "flatten.json")
    with open(pipe, "w") as f:
        json.dump({"name": "flatten", "stages": [{"id": "r", "type": "read", "params": {"file": asset}},
                                                  {"id": "w", "type": "write", "input": "r", "params": {"file": flat}}]}, f)
    subprocess.run([meshmark, "run", pipe, "-q"], check=True)
    got, want = points(MeshMarkReader(FileName=asset)), points(MeshMarkReader(FileName=flat))
    if got != want or not got:
        fail("%s: the reader gives %d points, the command %d" % (ext, len(got), len(want)))
print("glTF and 3MF read as the command reads them")

# ParaView's own glTF reader gives a multiblock (a block per node and
# primitive): the MeshMark filters take it as one surface (the asset holds
# a mesh twice, overlapping: the blind methods' global statistics do not
# read on it, in the command either; the private method does).
pvgltf = glTFReader(FileName=os.path.join(work, "asset.glb"))
gltf_record = os.path.join(work, "gltf-record.json")
marked = MeshMarkSurfacePrivateEmbed(Input=MeshMarkSanitize(Input=pvgltf), KeyFile=key_file,
                                     PayloadHex="0123456789abcdef", RecordFile=gltf_record)
x = MeshMarkSurfacePrivateExtract(Input=marked, KeyFile=key_file, RecordFile=gltf_record,
                                  ExpectedPayloadHex="0123456789abcdef")
marked.UpdatePipeline()
out = sm.Fetch(marked)
ber = field(x, "ExtractedBER")
if out is None or out.GetClassName() != "vtkPolyData" or out.GetNumberOfPoints() == 0:
    fail("ParaView's glTF reader's multiblock: the embedding gives %s" % (out and out.GetClassName()))
elif ber != 0:
    fail("ParaView's glTF reader's multiblock: BER %s" % ber)
else:
    print("ParaView's glTF multiblock marked as one: %d points, BER %s" % (out.GetNumberOfPoints(), ber))

# 8. Values outside a property's domain, set from pvpython (as the GUI's
# boxes take them): the run fails and the output is empty, never the
# previous result, whatever the stage.
def npoints(algo):
    algo.UpdatePipeline()
    d = sm.Fetch(algo)
    return d.GetNumberOfPoints() if d is not None else 0


src = MeshMarkSanitize(Input=MeshMarkReader(FileName=mesh))
cases = ((MeshMarkNoiseAttack(Input=src), "Amplitude", -3),
         (MeshMarkSimplifyAttack(Input=src), "Percent", 150),
         (MeshMarkGeodesicVarEmbed(Input=src, KeyFile=key_file, PayloadHex="0123456789abcdef"),
          "Strength", 9),
         (MeshMarkChoMeanEmbed(Input=src, KeyFile=key_file, PayloadHex="0123456789abcdef"),
          "NumberOfBits", 0),
         (MeshMarkSurfaceDistance(Reference=src, Distorted=src), "NumberOfSamples", 5))
for proxy, prop, bad in cases:
    name = proxy.GetXMLName()
    if npoints(proxy) == 0:
        fail("%s: the good run gives no points" % name)
    setattr(proxy, prop, bad)
    got = npoints(proxy)
    if got != 0:
        fail("%s: %s = %s runs and shows %d points" % (name, prop, bad, got))
print("%d stages refuse a value outside their domain from pvpython" % len(cases))

if failures:
    print("%d failed" % len(failures))
    sys.exit(1)
print("PASS: paraview plugin")
