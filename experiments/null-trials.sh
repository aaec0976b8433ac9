#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The detection p-value's validation (docs/usage.md, "Detection decision"): null
# trials on every fetched mesh, positives on three meshes no method was
# tuned on. Writes experiments/results/null-trials/<method>/.
#   experiments/null-trials.sh [METHOD...]   (default: all methods)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
MM=${MESHMARK:-$here/build/bin/meshmark}
DATA=${MESHMARK_DATA:-$here/data/cache/meshes}
methods=("$@")
[ ${#methods[@]} -gt 0 ] || methods=(cho-mean cho-var geodesic-mean geodesic-var normal-bins)
for m in "${methods[@]}"; do
  trials=${TRIALS:-10000}
  [ $m = cho-mean ] && trials=${TRIALS:-100000}
  "$MM" null-trials --method "$m" --trials "$trials" --mesh-dir "$DATA" \
    --positive-meshes mushroom.off camel.off elephant.off \
    --out "$here/experiments/results/null-trials/$m"
  gzip -9f "$here/experiments/results/null-trials/$m/null.csv" # every trial's p-value, compressed
done
