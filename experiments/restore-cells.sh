#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Puts the cells of a committed (partial) bench run back into a bench
# folder, so that `meshmark bench CONFIG --out OUT` resumes where that run
# stopped (a cell is done when OUT/cells/ID.json holds the configuration's
# hash; nothing else of it is checked).
#   experiments/restore-cells.sh experiments/results/robustness-unseen/results.json.gz out/robustness-unseen
set -euo pipefail
in=${1:?usage: restore-cells.sh RESULTS.json[.gz] OUT}
out=${2:?usage: restore-cells.sh RESULTS.json[.gz] OUT}
mkdir -p "$out/cells"
case $in in
  *.gz) reader=(gunzip -c "$in") ;;
  *) reader=(cat "$in") ;;
esac
n=0
while IFS= read -r cell; do
  id=$(jq -r .id <<<"$cell")
  case $id in */* | .* | "" | null) echo "restore-cells: bad cell id '$id'" >&2; exit 3 ;; esac
  [ -e "$out/cells/$id.json" ] && continue
  printf '%s\n' "$cell" >"$out/cells/.$id.part"
  mv "$out/cells/.$id.part" "$out/cells/$id.json"
  n=$((n + 1))
done < <("${reader[@]}" | jq -c '.cells[]')
echo "restore-cells: $n cell(s) restored into $out/cells" >&2
