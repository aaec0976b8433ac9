# SPDX-License-Identifier: GPL-3.0-or-later
# `import meshmark` in plain Python (Debian's python3 and python3-vtk9, the
# package of scripts/python.sh): a pipeline built in Python embeds,
# attacks and extracts, and gives the command's bytes and readings.
#   test_python.py MESHMARK MESH WORKDIR
import json
import os
import subprocess
import sys

import vtk  # noqa: F401  (Debian's python3-vtk9)
import meshmark

meshmark_cmd, mesh, work = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
failures = []


def fail(what):
    failures.append(what)
    print("FAIL:", what)


key_file = os.path.join(work, "py-key.bin")
with open(key_file, "wb") as f:
    f.write(bytes(range(32)))
payload = "0123456789abcdef"

# The classes are there, from every module.
for name in ("vtkGeodesicEmbed", "vtkSurfacePrivateEmbed", "vtkNoiseAttack", "vtkMSDM2",
             "vtkMeshMarkReader", "vtkMeshMarkWriter", "vtkNormalBinsExtract"):
    if not hasattr(meshmark, name):
        fail("meshmark has no %s" % name)
f = meshmark.vtkGeodesicEmbed()
if not f.IsA("vtkPolyDataAlgorithm"):
    fail("vtkGeodesicEmbed is not a vtkPolyDataAlgorithm in Python")


def run(*args):
    subprocess.run([meshmark_cmd] + list(args) + ["-q"], check=True)


def read_bytes(path):
    with open(path, "rb") as fh:
        return fh.read()


# 1. Embed, as `meshmark embed` does: reader -> sanitize -> embed -> writer.
for method in ("geodesic-var", "surface-private"):
    cli_out = os.path.join(work, "cli-%s.off" % method)
    py_out = os.path.join(work, "py-%s.off" % method)
    args = ["embed", "--method", method, "--key-file", key_file, "--payload", payload,
            "-i", mesh, "-o", cli_out]
    if method == "surface-private":
        args += ["--record", os.path.join(work, "cli-record.json")]
    run(*args)
    reader = meshmark.vtkMeshMarkReader()
    reader.SetFileName(mesh)
    clean = meshmark.vtkMeshSanitize()
    clean.SetInputConnection(reader.GetOutputPort())
    if method == "geodesic-var":
        embed = meshmark.vtkGeodesicEmbed()
        embed.SetVariant(1)  # geodesic-var
    else:
        embed = meshmark.vtkSurfacePrivateEmbed()
        embed.SetRecordFile(os.path.join(work, "py-record.json"))
    if embed.GetMethodName() != method:
        fail("the embedding is %s, not %s" % (embed.GetMethodName(), method))
    embed.SetInputConnection(clean.GetOutputPort())
    embed.SetKeyFile(key_file)
    embed.SetPayloadHex(payload)
    writer = meshmark.vtkMeshMarkWriter()
    writer.SetInputConnection(embed.GetOutputPort())
    writer.SetFileName(py_out)
    writer.Write()
    if read_bytes(py_out) != read_bytes(cli_out):
        fail("%s: Python's copy differs from meshmark embed's" % method)
    else:
        print("%s: Python's copy is meshmark embed's, byte for byte (%d bytes)"
              % (method, len(read_bytes(py_out))))

# 2. Attack (noise 0.1 %, seed 7) and extract in Python: the command's bytes
# and the command's reading.
marked = os.path.join(work, "cli-geodesic-var.off")
cli_noisy = os.path.join(work, "cli-noisy.off")
run("attack", "noise:0.1", "--seed", "7", "-i", marked, "-o", cli_noisy)
reader = meshmark.vtkMeshMarkReader()
reader.SetFileName(marked)
noise = meshmark.vtkNoiseAttack()
noise.SetInputConnection(reader.GetOutputPort())
noise.SetAmplitude(0.1)
noise.SetSeed(7)
py_noisy = os.path.join(work, "py-noisy.off")
writer = meshmark.vtkMeshMarkWriter()
writer.SetInputConnection(noise.GetOutputPort())
writer.SetFileName(py_noisy)
writer.Write()
if read_bytes(py_noisy) != read_bytes(cli_noisy):
    fail("noise seed 7: Python's copy differs from meshmark attack's")
extract = meshmark.vtkGeodesicExtract()
extract.SetVariant(1)
extract.SetInputConnection(noise.GetOutputPort())
extract.SetKeyFile(key_file)
extract.SetExpectedPayloadHex(payload)
extract.Update()
fd = extract.GetOutput().GetFieldData()
ber = fd.GetArray("ExtractedBER").GetValue(0)
detected = fd.GetArray("Detected").GetValue(0)
cli = json.loads(subprocess.run([meshmark_cmd, "extract", "--method", "geodesic-var", "--key-file",
                                 key_file, "--expect", payload, "-i", cli_noisy, "--json"],
                                check=True, capture_output=True, text=True).stdout)
if ber != cli["ber"] or bool(detected) != cli["detected"]:
    fail("extraction after noise: Python BER %s detected %s, the command %s %s"
         % (ber, detected, cli["ber"], cli["detected"]))
else:
    print("noise 0.1 %% seed 7 then extraction: BER %s, detected %s, as the command" % (ber, bool(detected)))

# 3. A value outside its domain fails the run, named, the output empty.
noise.SetAmplitude(-3)
noise.Update()
if noise.GetOutput().GetNumberOfPoints() != 0:
    fail("Amplitude -3 ran in Python")

if failures:
    print("%d failed" % len(failures))
    sys.exit(1)
print("PASS: python")
