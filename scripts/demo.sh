#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The main job on a default mesh (the Stanford bunny of libcgal-demo):
# embed a 64-bit payload, attack the result with noise, extract, and print
# the payload found, the BER and the embedding distortion; then render the
# displacement and the soft values read to PNG pictures.
#   bash scripts/demo.sh [MESH] [METHOD]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
MM=build/bin/meshmark
mesh=${1:-$(bash data/fetch.sh --path)/bunny00.off}
method=${2:-cho-mean}
out=out/demo
mkdir -p "$out"
key="$out/demo.key"
# A fresh random key per demo: keep it to extract later.
[ -s "$key" ] || head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$key"
payload=c0ffee0123456789
name=$(basename "$mesh")
name=${name%%.*}

echo "== embed $payload ($method) into $mesh"
$MM embed --method "$method" --key-file "$key" --payload "$payload" \
  -i "$mesh" -o "$out/$name-marked.vtp" --inspect "$out/$name-inspect.vtp" --json >"$out/embed.json"
echo "== embedding distortion (Metro-style, against the original)"
$MM compare "$mesh" "$out/$name-marked.vtp" --json >"$out/compare.json"
echo "== attack: uniform noise, 0.1 % of the mean vertex distance to the centre"
$MM attack noise:0.1 --seed 1 -i "$out/$name-marked.vtp" -o "$out/$name-noisy.vtp"
echo "== extract from the attacked copy"
$MM extract --method "$method" --key-file "$key" -i "$out/$name-noisy.vtp" \
  --expect "$payload" --json >"$out/extract.json"

jq -r --slurpfile e "$out/embed.json" --slurpfile c "$out/compare.json" '
  "payload embedded:     \(.expected_payload)",
  "payload found:        \(.payload)",
  "BER after noise:      \(.ber)",
  "embedding distortion: MRMS \($c[0].mrms_percent * 10000 | round / 10000) %, Hausdorff \($c[0].hausdorff_percent * 10000 | round / 10000) % of the bounding-box diagonal",
  "vertices:             \($e[0].vertices)"' "$out/extract.json"
echo "== pictures"
$MM render -i "$out/$name-marked.vtp" --reference "$mesh" -o "$out/$name-displacement.png" -q
$MM render --extract-json "$out/extract.json" -o "$out/$name-soft-values.png" --size 900x450 -q
echo "files in $out/: $name-displacement.png (where the mark moved the surface), $name-soft-values.png"
echo "(what each bit read after the attack); $name-inspect.vtp shows BinId and Displacement in ParaView"
