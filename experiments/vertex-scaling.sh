#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Seconds per vertex against mesh size, every method (issue: catalogue
# scale, deliverables 4 and 5): the dragon (437,645 vertices) and the
# dragon after one Loop subdivision (1,746,901), `meshmark embed --json`
# once each at the method's default strength, 64 bits, the embed stage's
# time and the whole command's. BIG=1 adds a second subdivision (about 7M
# vertices) when memory allows.
# Usage: experiments/vertex-scaling.sh [OUT] (default experiments/results/vertex-scaling)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-experiments/results/vertex-scaling}
MM=${MM:-$PWD/build/bin/meshmark}
WORK=${WORK:-/tmp/vertex-scaling}
METHODS=${METHODS:-cho-mean cho-var geodesic-mean geodesic-var geodesic-robust geodesic-private normal-bins surface-private}
bash data/fetch.sh >/dev/null
mkdir -p "$WORK" "$OUT"
printf 'vertex scaling key' >"$WORK/key.bin"
meshes=(data/cache/meshes/dragon_vrip.ply.gz "$WORK/dragon-loop.vtp")
[ -f "$WORK/dragon-loop.vtp" ] || $MM attack subdivide:loop -i data/cache/meshes/dragon_vrip.ply.gz -o "$WORK/dragon-loop.vtp" -q
if [ -n "${BIG:-}" ]; then
  [ -f "$WORK/dragon-loop2.vtp" ] || $MM attack subdivide:loop -i "$WORK/dragon-loop.vtp" -o "$WORK/dragon-loop2.vtp" -q
  meshes+=("$WORK/dragon-loop2.vtp")
fi
csv="$OUT/runs.csv"
echo "method,mesh,vertices,embed_s,whole_s,max_rss_kb,unreached_bits" >"$csv"
for m in $METHODS; do
  for mesh in "${meshes[@]}"; do
    rec=()
    case $m in geodesic-private | normal-bins | surface-private) rec=(--record "$WORK/$m.record.json") ;; esac
    /usr/bin/time -f "%M" -o "$WORK/rss" $MM embed -i "$mesh" -o "$WORK/out.vtp" --method "$m" \
      --payload 0123456789abcdef --key-file "$WORK/key.bin" "${rec[@]}" --json -q >"$WORK/e.json"
    jq -r --arg m "$m" --arg mesh "$(basename "$mesh")" --arg rss "$(tail -1 "$WORK/rss")" \
      '[$m, $mesh, .vertices, .stage_seconds.embed, .seconds, $rss, .unreached_bits] | @csv' "$WORK/e.json" | tr -d '"' >>"$csv"
    tail -1 "$csv"
  done
done
python3 - "$csv" "$OUT/README.md" <<'PY'
import collections, csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
by = collections.defaultdict(list)
for r in rows:
    by[r["method"]].append(r)
lines = ["# Seconds per vertex against mesh size", "",
         "`bash experiments/vertex-scaling.sh`: `meshmark embed --json` once per method and mesh (default strength, 64 bits, 2 threads); "
         "per vertex = the embed stage's seconds / vertices; ratio = the largest mesh's per-vertex time over the dragon's (target 1.3x).", "",
         "| method | mesh | vertices | embed stage, s | whole, s | embed per vertex, µs | ratio | peak memory, bytes per vertex | bits short of their target |",
         "|---|---|---|---|---|---|---|---|---|"]
for m, rs in by.items():
    base = float(rs[0]["embed_s"]) / int(rs[0]["vertices"])
    for r in rs:
        v = int(r["vertices"]); e = float(r["embed_s"])
        lines.append("| %s | %s | %d | %.2f | %.2f | %.2f | %.2fx | %.0f | %s of 64 |" % (m, r["mesh"], v, e, float(r["whole_s"]), 1e6 * e / v, (e / v) / base, 1024 * int(r["max_rss_kb"]) / v, r["unreached_bits"]))
open(sys.argv[2], "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
