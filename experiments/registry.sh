#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The registry's part of each copy a batch issues (Registry::RecordCopy, the
# batch's own commit path) on registries of 10^3, 10^5 and 10^6 copies, and
# opening and verifying them (perf/registry_bench.cpp). Writes
# experiments/results/registry/ (the Google Benchmark JSON and report.md). The
# registries (10^6 copies: 0.56 GB) are made once in REGISTRY_BENCH_DIR
# (default /tmp/meshmark-registry-bench) and kept for the next run.
#   bash experiments/registry.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
B=${MESHMARK_BIN:-$here/build/bin}
OUT=${REGISTRY_OUT:-$here/experiments/results/registry}
DIR=${REGISTRY_BENCH_DIR:-/tmp/meshmark-registry-bench}
mkdir -p "$OUT" "$DIR"
# REGISTRY_REPORT_ONLY=1: the report from the JSON already there.
if [ -z "${REGISTRY_REPORT_ONLY:-}" ]; then
  MESHMARK_BENCH_DIR=$DIR "$B/registry_bench" --benchmark_out="$OUT/registry_bench.json" \
    --benchmark_out_format=json >&2
fi
ms() { jq -r --arg n "$1" '.benchmarks[] | select(.run_name == $n) | .real_time' "$OUT/registry_bench.json"; }
c3=$(ms RegistryCommit/1000/min_time:3.000)
c5=$(ms RegistryCommit/100000/min_time:3.000)
c6=$(ms RegistryCommit/1000000/min_time:3.000)
o3=$(ms RegistryOpen/1000/iterations:3)
o5=$(ms RegistryOpen/100000/iterations:3)
o6=$(ms RegistryOpen/1000000/iterations:3)
{
  echo "# The registry's part of a copy"
  echo
  echo "\`bash experiments/registry.sh\` on $(nproc) cores, $(date -u +%Y-%m-%d). Commit: one"
  echo "\`Registry::RecordCopy\` (the batch's call after each copy's rename: its"
  echo "transaction, the row's MAC, one term of the multiset sum, one head), on a"
  echo "registry already holding N copies (100 licensees, N/100 models). Open: the"
  echo "constructor (the schema, every row's MAC, the sum, the last head)."
  echo
  echo "| copies in the registry | commit, ms per copy | open and verify, s |"
  echo "|---|---|---|"
  awk -v c="$c3" -v o="$o3" 'BEGIN { printf "| 10^3 | %.3f | %.3f |\n", c, o / 1000 }'
  awk -v c="$c5" -v o="$o5" 'BEGIN { printf "| 10^5 | %.3f | %.3f |\n", c, o / 1000 }'
  awk -v c="$c6" -v o="$o6" 'BEGIN { printf "| 10^6 | %.3f | %.3f |\n", c, o / 1000 }'
  echo
  awk -v a="$c6" -v b="$c3" 'BEGIN { printf "Commit at 10^6 over 10^3: %.2fx (goal: within 1.5x, at most 5 ms).\n", a / b }'
  echo
  echo "Before (schema version 3, every commit re-reading every row for the digest):"
  echo "about 5 ms a copy on an empty registry and 55 ms at 10^4 rows (issue \"The"
  echo "registry is evidence\")."
} >"$OUT/report.md"
cat "$OUT/report.md"
