#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The picture of a robustness run's most visible embedding: the cell of
# largest MSDM2 (every method and operating point of the run), embedded
# again exactly (`meshmark bench --rebuild-cell`), rendered coloured by the
# displacement from the original (`meshmark render --reference`).
#   experiments/robustness-picture.sh CONFIG RESULTS.json[.gz] OUT.png
# METHOD=NAME limits the choice to one method's cells.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
MM=${MESHMARK:-$here/build/bin/meshmark}
cfg=${1:?usage: robustness-picture.sh CONFIG RESULTS.json[.gz] OUT.png}
res=${2:?usage: robustness-picture.sh CONFIG RESULTS.json[.gz] OUT.png}
png=${3:?usage: robustness-picture.sh CONFIG RESULTS.json[.gz] OUT.png}
case $res in *.gz) reader=(gunzip -c "$res") ;; *) reader=(cat "$res") ;; esac
read -r id msdm2 mrms haus < <("${reader[@]}" | jq -r --arg method "${METHOD:-}" '[.cells[] | select(.error == null)
  | select($method == "" or .method == $method)]
  | max_by(.msdm2) | "\(.id) \(.msdm2) \(.mrms_percent) \(.hausdorff_percent)"')
[ -n "$id" ] && [ "$id" != null ] || { echo "robustness-picture: no cell in $res" >&2; exit 3; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$MM" bench "$cfg" --rebuild-cell "$id" --marked-out "$work/marked.vtp" --json -q >"$work/cell.json"
mesh=$(jq -r .mesh_file "$work/cell.json")
got=$(jq -r .msdm2 "$work/cell.json")
[ "$got" = "$msdm2" ] || { echo "robustness-picture: rebuilt MSDM2 $got, the cell's $msdm2" >&2; exit 1; }
title="most visible: $id (MSDM2 $(printf '%.3f' "$msdm2"), MRMS $(printf '%.4f' "$mrms") %, Hausdorff $(printf '%.3f' "$haus") %)"
"$MM" render -i "$work/marked.vtp" --reference "$mesh" -o "$png" --title "$title" -q
echo "robustness-picture: $png: $title" >&2
