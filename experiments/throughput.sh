#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Batch throughput against --jobs (issue: catalogue scale, deliverable 4):
# a catalogue of 20 models of 0.8k-38k vertices (the fetched meshes and
# the first three unseen sets, which this measures only for speed) x
# LICENSEES licensees, for cho-mean, geodesic-var and surface-private, with
# --jobs 1 and --jobs 2, RUNS interleaved runs (the median kept). With
# BEFORE=path/to/an/older/meshmark, that binary is run the same way.
# Usage: experiments/throughput.sh [OUT] (default experiments/results/throughput)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
OUT=${1:-experiments/results/throughput}
MM=${MM:-$ROOT/build/bin/meshmark}
BEFORE=${BEFORE:-}
RUNS=${RUNS:-3}
LICENSEES=${LICENSEES:-10}
METHODS=${METHODS:-"cho-mean geodesic-var surface-private"}
TARGET=${TARGET:-} # a target_mrms for every job (each model calibrated), or none
WORK=${WORK:-/tmp/throughput}
rm -rf "$WORK"
mkdir -p "$OUT"
. experiments/catalogue-20.sh
inputs=$(catalogue_20 "$WORK")
printf 'throughput key' >"$WORK/key.bin"
lic=$(seq 0 $((LICENSEES - 1)) | sed 's/^/"l/; s/$/"/' | paste -sd,)
echo "binary,method,jobs,run,copies,seconds,copies_per_s" >"$OUT/runs.csv"
extra=""
[ -n "$TARGET" ] && extra=", \"target_mrms\": $TARGET"
bins=(now)
[ -n "$BEFORE" ] && bins+=(before)
for run in $(seq 1 "$RUNS"); do
  for m in $METHODS; do
    for b in "${bins[@]}"; do
      bin=$MM
      [ $b = before ] && bin=$BEFORE
      for j in 1 2; do
        rm -rf "$WORK/out"
        cat >"$WORK/job.json" <<JSON
{ "kind": "embed", "inputs": [$inputs], "out": "out", "key_file": "key.bin",
  "licensees": [$lic], "method": "$m"$extra }
JSON
        s=$(date +%s.%N)
        "$bin" batch "$WORK/job.json" --jobs $j -q >/dev/null
        e=$(echo "$(date +%s.%N) - $s" | bc -l)
        n=$((20 * LICENSEES))
        printf '%s,%s,%s,%s,%s,%.2f,%.2f\n' $b $m $j $run $n "$e" "$(echo "$n / $e" | bc -l)" | tee -a "$OUT/runs.csv"
      done
    done
  done
done
python3 - "$OUT" "$TARGET" <<'PY'
import csv, collections, statistics, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(out + "/runs.csv")))
med = collections.defaultdict(list)
for r in rows:
    med[(r["binary"], r["method"], int(r["jobs"]))].append(float(r["copies_per_s"]))
lines = ["# Batch throughput against --jobs", "", "`bash experiments/throughput.sh`: 20 models (0.8k-38k vertices) x %d licensees, medians of %d interleaved runs, copies per second%s." % (int(rows[0]["copies"]) // 20, max(int(r["run"]) for r in rows), (", target_mrms " + sys.argv[2]) if len(sys.argv) > 2 and sys.argv[2] else ""), "",
         "| binary | method | --jobs 1 | --jobs 2 | speed-up |", "|---|---|---|---|---|"]
for (b, m, j) in sorted(k for k in med if k[2] == 1):
    one = statistics.median(med[(b, m, 1)]); two = statistics.median(med[(b, m, 2)])
    lines.append("| %s | %s | %.2f | %.2f | %.2fx |" % (b, m, one, two, two / one))
open(out + "/README.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
