#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Outputs a refactoring must leave byte-identical, with their sha256 in
# OUT/sums.txt: every method's marked copy, record and inspect file on two
# fetched meshes, every method's extract --json (timings removed) on its
# copy and on an attacked copy, a quick bench's results, and a batch embed
# (a blind and a private method) with a trace job: reports (times and the
# registry's head removed) and the registry's rows (without `created`).
#   bash scripts/identity-outputs.sh OUT [BIN]
# Compare two runs with: diff OUT1/sums.txt OUT2/sums.txt
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:?output folder}
B=${2:-$here/build/bin}
MM=$B/meshmark
DATA=${MESHMARK_DATA:-$here/data/cache/meshes}
rm -rf "$OUT" && mkdir -p "$OUT"
printf 'identity key\n' >"$OUT/key"
K=(--key-file "$OUT/key")
strip() { jq -S 'del(.stage_seconds, .seconds, .input, .output, .inspect, .calibration_seconds)' "$@"; }
for mesh in cow.off elephant.off; do
  for m in $("$MM" methods --json | jq -r '.methods[].name'); do
    base="$OUT/$m-${mesh%.off}"
    rec=()
    if [ "$("$MM" methods --json | jq -r --arg m "$m" '.methods[] | select(.name == $m) | .needs_record')" = true ]; then
      rec=(--record "$base.record.json")
    fi
    "$MM" embed --method "$m" "${K[@]}" "${rec[@]}" --message id -i "$DATA/$mesh" -o "$base.vtp" \
      --inspect "$base-inspect.vtp" --json -q | strip >"$base-embed.json"
    "$MM" extract --method "$m" "${K[@]}" "${rec[@]}" --bits 64 -i "$base.vtp" --expect-message id --json -q |
      strip >"$base-extract.json"
    "$MM" attack noise:0.1 similarity --seed 5 -i "$base.vtp" -o "$base-attacked.vtp" -q
    "$MM" extract --method "$m" "${K[@]}" "${rec[@]}" --bits 64 -i "$base-attacked.vtp" --expect-message id \
      --inspect "$base-attacked-extract-inspect.vtp" --json -q | strip >"$base-attacked-extract.json"
  done
done
"$MM" bench "$here/experiments/quick.json" --out "$OUT/bench" --jobs 2 -q >/dev/null
jq -S 'del(.. | .seconds?, .embed_seconds?, .extract_seconds?, .calibration_seconds?,
  .embed_and_calibrate_seconds?, .attack_seconds?, .extract_seconds?) | del(.out?, .config?)' \
  "$OUT/bench/results.json" >"$OUT/bench-results.json"
cp "$OUT/bench/results.csv" "$OUT/bench-results.csv"
rm -rf "$OUT/bench"
# A catalogue: a blind and a private method, three licensees, a trace job.
for m in geodesic-var surface-private; do
  J="$OUT/job-$m"
  mkdir -p "$J/cat" "$J/suspects"
  cp "$DATA/cow.off" "$DATA/camel.off" "$J/cat/"
  cp "$OUT/key" "$J/key"
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key", "licensees": ["ann", "ben", "cat"], "method": "%s" }' "$m" >"$J/embed.json"
  "$MM" batch "$J/embed.json" -q --jobs 2 >/dev/null
  "$MM" attack noise:0.05 --seed 2 -i "$J/out/cat/camel.off/ben.off" -o "$J/suspects/s1.off" -q
  cp "$J/out/cat/cow.off/cat.off" "$J/suspects/s2.off"
  printf '{ "kind": "trace", "inputs": ["suspects/*"], "out": "traced", "registry": "out/registry.sqlite", "key_file": "key" }' >"$J/trace.json"
  "$MM" batch "$J/trace.json" -q --jobs 2 >/dev/null
  jq -S 'del(.registry_head, .job, .registry)' "$J/out/batch-report.json" >"$OUT/$m-batch-report.json"
  jq -S 'del(.registry_head, .job, .registry) | del(.suspects[].registry_head)' \
    "$J/traced/trace-report.json" >"$OUT/$m-trace-report.json"
  "$MM" registry export --registry "$J/out/registry.sqlite" --key-file "$J/key" |
    jq -S 'del(.copies[].created)' >"$OUT/$m-registry.json"
  (cd "$J/out" && find cat -type f | sort | xargs sha256sum) >"$OUT/$m-copies.sha256"
  rm -rf "$J"
done
(cd "$OUT" && find . -type f ! -name sums.txt ! -name key | sort | xargs sha256sum) >"$OUT/sums.txt"
echo "identity outputs: $(wc -l <"$OUT/sums.txt") files in $OUT/sums.txt" >&2
