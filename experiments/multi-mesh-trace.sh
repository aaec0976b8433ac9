#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Issue 34's multi-mesh tracing: for each method, a glTF asset of two
# fetched meshes (tests/cli/make_gltf.py: fandisk as the part, the
# mushroom as a bolt instanced twice) is marked in batch for three
# licensees, and ben's copy is traced as the whole asset, as the asset
# flattened into one PLY by assimp, and as its largest mesh alone (the
# part's node only). Prints a Markdown table.
#   experiments/multi-mesh-trace.sh [OUT]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
MM=${MESHMARK:-$here/build/bin/meshmark}
DATA=${MESHMARK_DATA:-$here/data/cache/meshes}
OUT=${1:-$here/out/multi-mesh-trace}
rm -rf "$OUT" && mkdir -p "$OUT/cat"
python3 "$here/tests/cli/make_gltf.py" "$DATA/fandisk.off" "$DATA/mushroom.off" "$OUT/cat/asset.glb"
printf 'multi-mesh trace key' >"$OUT/key"
python3 - "$OUT" <<'PY'
import json, struct, sys
# The largest mesh alone: the same file with the root's children cut to
# the part (node 1); for each method's copy, made below.
open(sys.argv[1] + '/cut.py', 'w').write('''
import json, struct, sys
data = open(sys.argv[1], 'rb').read()
n = struct.unpack_from('<I', data, 12)[0]
doc = json.loads(data[20:20 + n])
doc['nodes'][0]['children'] = [1]
j = json.dumps(doc).encode(); j += b' ' * (-len(j) % 4)
rest = data[20 + n:]
open(sys.argv[2], 'wb').write(b'glTF' + struct.pack('<II', 2, 20 + len(j) + len(rest)) + struct.pack('<II', len(j), 0x4E4F534A) + j + rest)
''')
PY
echo "| method | whole asset | flattened by assimp | largest mesh alone |"
echo "|---|---|---|---|"
for m in $("$MM" methods --json | jq -r '.methods[].name'); do
  J="$OUT/$m"
  printf '{ "kind": "embed", "inputs": ["cat/*"], "out": "%s", "key_file": "key", "licensees": ["ann", "ben", "cy"], "method": "%s" }' "$m" "$m" >"$OUT/$m.json"
  "$MM" batch "$OUT/$m.json" -q >/dev/null 2>&1 || { echo "| $m | (batch failed) | | |"; continue; }
  copy="$J/cat/asset.glb/ben.glb"
  assimp export "$copy" "$J/flat.ply" >/dev/null 2>&1
  python3 "$OUT/cut.py" "$copy" "$J/largest.glb"
  row="| $m |"
  for s in "$copy" "$J/flat.ply" "$J/largest.glb"; do
    r=$("$MM" trace -i "$s" --registry "$J/registry.sqlite" --key-file "$OUT/key" --json 2>/dev/null || true)
    who=$(jq -r '.licensee // "nobody"' <<<"$r")
    best=$(jq -r '.scores[0] | "\(.agreeing_bits)/\(.bits)"' <<<"$r" 2>/dev/null || echo "?")
    row="$row $who ($best bits) |"
  done
  echo "$row"
done
