#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Trace seconds per suspect against the registry's size (perf/trace_bench.cpp):
# a surface-private copy of bunny00 traced against 10^3, 10^5 and 10^6
# copies (10, 1,000 and 10,000 models x 100 licensees; every model but the
# real one a decoy with its record), the index built once per registry, and the
# extraction alone. Writes experiments/results/trace-scale/ (the Google
# Benchmark JSON and report.md).
#   bash experiments/trace-scale.sh
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
B=${MESHMARK_BIN:-$here/build/bin}
OUT=${TRACE_SCALE_OUT:-$here/experiments/results/trace-scale}
mkdir -p "$OUT"
if [ -z "${TRACE_SCALE_REPORT_ONLY:-}" ]; then
  MESHMARK_DATA=$(bash "$here/data/fetch.sh" --path) "$B/trace_bench" \
    --benchmark_out="$OUT/trace_bench.json" --benchmark_out_format=json >&2
fi
ms() { jq -r --arg n "$1" '.benchmarks[] | select(.run_name == $n) | .real_time' "$OUT/trace_bench.json"; }
read3=$(ms ReadMark)
{
  echo "# Trace seconds per suspect against the registry's size"
  echo
  echo "\`bash experiments/trace-scale.sh\` (perf/trace_bench.cpp), $(nproc) cores, one thread."
  echo "A surface-private copy of bunny00 (64 bits) in another pose, traced as \`meshmark trace\` does;"
  echo "models x 100 licensees in memory, every model but the real one a decoy (perf/decoys.h: bunny00 stretched, with its record; 64 distinct decoys), ranked by registration."
  echo
  echo "| copies (rows) | models | index build (ms, once per registry) | trace per suspect (ms) | of which beyond reading the mark (ms) |"
  echo "|---|---|---|---|---|"
  for n in 1000 100000 1000000; do
    b=$(ms "TraceIndexBuild/$n"); t=$(ms "TraceSuspect/$n")
    printf '| %s | %s | %.0f | %.0f | %.0f |\n' "$n" "$((n / 100))" "$b" "$t" "$(echo "$t - $read3" | bc -l)"
  done
  echo
  printf 'Reading the mark alone (ReadSoftValues with the record): %.0f ms.\n' "$read3"
} >"$OUT/report.md"
cat "$OUT/report.md"
