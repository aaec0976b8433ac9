#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The main job on a default mesh (the Stanford bunny of libcgal-demo):
# embed a text into 172 raw bits with error correction (surface-private:
# key-signed smooth bumps of the surface, read with the owner's record
# against the original's samples), attack the copy with a realistic chain
# (simplify 50 %, noise 0.1 %, a similarity), extract, and print the text
# recovered, decoded_ok, the raw BER and the embedding distortion; then
# render the displacement and the soft values read to PNG pictures. A
# private method's record is written to out/demo/demo-record.json.
#   bash scripts/demo.sh [MESH] [METHOD] [STRENGTH]   (strength: the method's default)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
MM=build/bin/meshmark
mesh=${1:-$(bash data/fetch.sh --path)/bunny00.off}
method=${2:-surface-private}
strength=${3:-}
out=out/demo
mkdir -p "$out"
key="$out/demo.key"
# A fresh random key per demo: keep it to extract later.
[ -s "$key" ] || head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$key"
message=MeshMark # 8 bytes: the 64 payload bits that 172 bits carry with --ecc
mark=(--method "$method" --ecc --bits 172)
[ -z "$strength" ] || mark+=(--strength "$strength")
# A private method reads with the owner's record that its embedding writes.
if [ "$($MM methods --json | jq -r --arg m "$method" '.methods[] | select(.name == $m) | .blind')" = false ]; then
  mark+=(--record "$out/demo-record.json")
fi
name=$(basename "$mesh")
name=${name%%.*}

echo "== embed the text \"$message\" ($method${strength:+, strength $strength}, 172 bits with error correction) into $mesh"
$MM embed "${mark[@]}" --key-file "$key" --message "$message" \
  -i "$mesh" -o "$out/$name-marked.vtp" --inspect "$out/$name-inspect.vtp" --json >"$out/embed.json"
echo "== embedding distortion (Metro-style, against the original)"
$MM compare "$mesh" "$out/$name-marked.vtp" --json >"$out/compare.json"
echo "== attack chain: simplify 50 % (QEM), uniform noise 0.1 %, a random similarity"
$MM attack simplify:50 noise:0.1 similarity --seed 1 -i "$out/$name-marked.vtp" -o "$out/$name-attacked.vtp"
echo "== extract from the attacked copy"
$MM extract "${mark[@]}" --key-file "$key" -i "$out/$name-attacked.vtp" \
  --expect-message "$message" --json >"$out/extract.json"

jq -r --slurpfile e "$out/embed.json" --slurpfile c "$out/compare.json" --arg m "$message" '
  "text embedded:        \($m)",
  "text recovered:       \(.message // "(none)")",
  "decoded_ok:           \(.decoded_ok)",
  "raw BER after attack: \(.ber * 10000 | round / 10000) (\(.num_bits) bits)",
  "embedding distortion: MRMS \($c[0].mrms_percent * 10000 | round / 10000) %, Hausdorff \($c[0].hausdorff_percent * 10000 | round / 10000) % of the bounding-box diagonal, MSDM2 \($c[0].msdm2 * 1000 | round / 1000)",
  "vertices:             \($e[0].vertices)"' "$out/extract.json"
echo "== pictures"
$MM render -i "$out/$name-marked.vtp" --reference "$mesh" -o "$out/$name-displacement.png" -q
$MM render --extract-json "$out/extract.json" -o "$out/$name-soft-values.png" --size 900x450 -q
echo "files in $out/: $name-displacement.png (where the mark moved the surface), $name-soft-values.png"
echo "(what each bit read after the attack); $name-inspect.vtp shows the regions (StripId, BinId or SurfacePatch) and Displacement in ParaView"
