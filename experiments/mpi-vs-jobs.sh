#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# mpirun -np 2 against --jobs 2 on one machine (issue: catalogue scale,
# deliverable 4): the 20 models of experiments/throughput.sh x 50
# licensees, RUNS interleaved runs per method, copies per second.
# Usage: experiments/mpi-vs-jobs.sh [OUT] (default experiments/results/throughput)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
OUT=${1:-experiments/results/throughput}
MM=${MM:-$ROOT/build/bin/meshmark}
RUNS=${RUNS:-5}
METHODS=${METHODS:-"cho-mean geodesic-var"}
WORK=${WORK:-/tmp/mpi-vs-jobs}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rm -rf "$WORK"
mkdir -p "$OUT"
. experiments/catalogue-20.sh
inputs=$(catalogue_20 "$WORK")
printf 'mpi key' >"$WORK/key.bin"
lic=$(seq 0 49 | sed 's/^/"l/; s/$/"/' | paste -sd,)
echo "method,runner,run,copies,seconds,copies_per_s" >"$OUT/mpi-vs-jobs.csv"
for run in $(seq 1 "$RUNS"); do
  for m in $METHODS; do
    echo "{ \"kind\": \"embed\", \"inputs\": [$inputs], \"out\": \"out\", \"key_file\": \"key.bin\", \"licensees\": [$lic], \"method\": \"$m\" }" >"$WORK/job.json"
    for r in jobs mpi; do
      rm -rf "$WORK/out"
      s=$(date +%s.%N)
      if [ $r = jobs ]; then
        "$MM" batch "$WORK/job.json" --jobs 2 -q >/dev/null 2>&1
      else
        mpirun --oversubscribe -np 2 "$MM" batch "$WORK/job.json" --jobs 1 -q >/dev/null 2>&1
      fi
      e=$(echo "$(date +%s.%N) - $s" | bc -l)
      printf '%s,%s,%s,1000,%.2f,%.2f\n' $m $r $run "$e" "$(echo "1000 / $e" | bc -l)" | tee -a "$OUT/mpi-vs-jobs.csv"
    done
  done
done
python3 - "$OUT" <<'PY'
import csv, collections, statistics, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(out + "/mpi-vs-jobs.csv")))
v = collections.defaultdict(list)
for r in rows:
    v[(r["method"], r["runner"])].append(float(r["copies_per_s"]))
lines = ["# mpirun -np 2 against --jobs 2", "", "`bash experiments/mpi-vs-jobs.sh`: 20 models x 50 licensees (1,000 copies), medians of %d interleaved runs, copies per second." % max(int(r["run"]) for r in rows), "", "| method | --jobs 2 | mpirun -np 2 --jobs 1 | ratio |", "|---|---|---|---|"]
for m in sorted({k[0] for k in v}):
    j = statistics.median(v[(m, "jobs")]); p = statistics.median(v[(m, "mpi")])
    lines.append("| %s | %.1f | %.1f | %.3fx |" % (m, j, p, p / j))
open(out + "/mpi-vs-jobs.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
