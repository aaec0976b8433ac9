#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Writes the committed form of a robustness run: the bench's reports of
# the cells done so far (report.md, results.csv, plots/), results.json
# gzipped (the cells, for experiments/restore-cells.sh), and the analysis tables
# (experiments/robustness-analysis.py) as TABLES.md; the plots once the run is
# complete.
#   experiments/robustness-report.sh CONFIG RUN_DIR RESULTS_DIR
# e.g. experiments/robustness-report.sh experiments/robustness-unseen.json out/robustness-unseen experiments/results/robustness-unseen
# NEW=M1,M2 names the new methods of the analysis (its --new; default the
# script's: geodesic-robust,geodesic-private).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
MM=${MESHMARK:-$here/build/bin/meshmark}
cfg=${1:?usage: robustness-report.sh CONFIG RUN_DIR RESULTS_DIR}
run=${2:?usage: robustness-report.sh CONFIG RUN_DIR RESULTS_DIR}
dest=${3:?usage: robustness-report.sh CONFIG RUN_DIR RESULTS_DIR}
[ -d "$run/cells" ] || { echo "robustness-report: no $run/cells" >&2; exit 3; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/cells"
cp "$run"/cells/*.json "$work/cells/"
"$MM" bench "$cfg" --out "$work" --report-only -q
mkdir -p "$dest"
rm -rf "$dest/plots"
# The plots only of a complete run (a partial one would change them at
# every snapshot).
if [ "$(jq -r .partial "$work/results.json")" = false ]; then
  cp -r "$work/plots" "$dest/plots" 2>/dev/null || true
fi
cp "$work/report.md" "$work/results.csv" "$dest/"
gzip -9 -c "$work/results.json" >"$dest/.results.json.gz.part"
mv "$dest/.results.json.gz.part" "$dest/results.json.gz"
python3 "$here/experiments/robustness-analysis.py" "$work/results.json" ${NEW:+--new "$NEW"} >"$dest/.TABLES.md.part"
mv "$dest/.TABLES.md.part" "$dest/TABLES.md"
echo "robustness-report: wrote $dest ($(jq -r '"\(.cells | length) of \(.cells_in_config) cells"' "$work/results.json"))" >&2
