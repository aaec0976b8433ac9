#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The licensee code at catalogue scale (issue: catalogue scale, deliverable 1):
#   - `meshmark codes`: per (payload bits, licensees) the minimum distance of
#     the issued codewords (measured), the agreeing bits a trace needs at a
#     false-accusation probability of 1e-6 with every hypothesis counted and
#     the bit error rate that leaves;
#   - trace trials with geodesic-robust (the best blind method) at 64, 1,000
#     and 65,536 licensees: copies of nobody's, of one licensee's and
#     averages of two licensees' copies, attacked by the protocol's attacks,
#     each scored against every codeword as `meshmark trace` scores it.
# Usage: experiments/licensee-codes.sh [OUT] (default experiments/results/licensee-codes)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-experiments/results/licensee-codes}
MM=${MM:-build/bin/meshmark}
MESHES=${MESHES:-data/cache/unseen2}
mkdir -p "$OUT"
export MESHMARK_KEY=unused # the trials draw a fresh key each
$MM codes --bits 32 64 100 128 172 256 1024 --licensees 64 1000 32768 65536 131072 >"$OUT/codes.txt"
$MM codes --bits 32 64 100 128 172 256 1024 --licensees 64 1000 32768 65536 131072 --json >"$OUT/codes.json"
for L in 64 1000 65536; do
  $MM trace-trials --method geodesic-robust --trials 240 --mesh-dir "$MESHES" --licensees $L \
    --out "$OUT/L$L" -q --jobs 2 --seed 7
done
# Whom the two-copy averages and the single copies accused.
for L in 64 1000 65536; do
  awk -F, -v L=$L 'NR > 1 && $2 == "collusion" { n++; if ($6 != "") { split($5, g, "+");
      if ($6 == g[1] || $6 == g[2]) ok++; else bad++ } }
    NR > 1 && $2 == "guilty" { m++; if ($6 == $5) right++; else if ($6 != "") wrong++ }
    NR > 1 && $2 == "nobody" && $6 != "" { framed++ }
    END { printf "L=%s: two-copy averages %d, a colluder accused %d, an innocent accused %d; one guilty %d, accused %d, an innocent accused %d; copies of nobody accused %d\n",
      L, n, ok, bad, m, right, wrong, framed }' "$OUT/L$L/trials.csv"
done | tee "$OUT/accusations.txt"
