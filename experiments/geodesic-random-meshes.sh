#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The geodesic methods through the command on meshes issue 4 does not name:
# a random key and payload per run, strength calibrated to MRMS 0.02 %, then
# extraction from the file and from a copy in a random pose and vertex order.
#   bash experiments/geodesic-random-meshes.sh [MESH ...]   (names in the fetched-mesh folder)
set -euo pipefail
cd "$(dirname "$0")/.."
MM=${MESHMARK:-build/bin/meshmark}
DATA=$(bash data/fetch.sh --path)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
[ $# -gt 0 ] || set -- camel.off cow.off elephant.off man.off mushroom.off dragon_vrip_res3.ply.gz bunny.js
printf '| mesh | method | strength | unreached | BER file | BER moved + reordered |\n|---|---|---|---|---|---|\n'
for mesh in "$@"; do
  for method in geodesic-mean geodesic-var; do
    head -c 16 /dev/urandom | od -An -tx1 | tr -d ' \n' >"$WORK/key"
    payload=$(head -c 8 /dev/urandom | od -An -tx1 | tr -d ' \n')
    if ! "$MM" embed -q --json --key-file "$WORK/key" --method "$method" --payload "$payload" \
      --target-mrms 0.02 -i "$DATA/$mesh" -o "$WORK/m.vtp" >"$WORK/e.json" 2>"$WORK/err"; then
      printf '| %s | %s | refused: %s | | | |\n' "$mesh" "$method" "$(tail -1 "$WORK/err")"
      continue
    fi
    "$MM" attack -q similarity reorder --seed "$RANDOM" -i "$WORK/m.vtp" -o "$WORK/s.vtp"
    b1=$("$MM" extract -q --json --key-file "$WORK/key" --method "$method" -i "$WORK/m.vtp" \
      --expect "$payload" | jq .ber)
    b2=$("$MM" extract -q --json --key-file "$WORK/key" --method "$method" -i "$WORK/s.vtp" \
      --expect "$payload" | jq .ber)
    printf '| %s | %s | %.3f | %s | %.3f | %.3f |\n' "$mesh" "$method" \
      "$(jq .strength "$WORK/e.json")" "$(jq .unreached_bits "$WORK/e.json")" "$b1" "$b2"
  done
done
