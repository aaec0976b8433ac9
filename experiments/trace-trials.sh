#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Tracing's validation (docs/batch.md): the false-accusation bound in both
# null cases and the accusations after every protocol attack, on fetched
# meshes no method was tuned on (not armadillo, not bunny00). Writes
# experiments/results/trace-trials/<method>/.
#   experiments/trace-trials.sh [METHOD...]   (default: cho-mean cho-var geodesic-var)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
MM=${MESHMARK:-$here/build/bin/meshmark}
DATA=${MESHMARK_DATA:-$here/data/cache/meshes}
methods=("$@")
[ ${#methods[@]} -gt 0 ] || methods=(cho-mean cho-var geodesic-var)
for m in "${methods[@]}"; do
  "$MM" trace-trials --method "$m" --trials "${TRIALS:-3000}" --mesh-dir "$DATA" \
    --meshes camel.off cow.off elephant.off elephant-with-holes.off fandisk.off man.off \
    mushroom.off bunny.js dragon_vrip_res3.ply.gz --licensees 50 --jobs "${JOBS:-0}" \
    --out "$here/experiments/results/trace-trials/$m"
  gzip -9f "$here/experiments/results/trace-trials/$m/trials.csv"
done
