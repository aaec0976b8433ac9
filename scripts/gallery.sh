#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Renders the gallery of docs/paraview.md (docs/gallery/) from fetched meshes with
# `meshmark render`; each picture's command is in docs/paraview.md.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
MM=build/bin/meshmark
M=$(bash data/fetch.sh --path)
g=docs/gallery
w=$(mktemp -d)
trap 'rm -rf "$w"' EXIT
printf 'gallery key' >"$w/key"
$MM embed -q --method geodesic-var --strength 0.7 --key-file "$w/key" --payload 0123456789abcdef \
  -i "$M/camel.off" -o "$w/camel.vtp" --inspect "$w/camel-inspect.vtp"
$MM render -q -i "$w/camel.vtp" --reference "$M/camel.off" -o "$g/camel-geodesic-var-displacement.png" --size 640x480
$MM render -q -i "$w/camel-inspect.vtp" --array StripId -o "$g/camel-geodesic-var-strips.png" --size 640x480
$MM embed -q --method normal-bins --record "$w/r.json" --key-file "$w/key" --payload 0123456789abcdef \
  -i "$M/armadillo.off" -o "$w/arma.vtp" --inspect "$w/arma-inspect.vtp"
$MM render -q -i "$w/arma-inspect.vtp" --array BinId -o "$g/armadillo-normal-bins-bins.png" --size 640x480
$MM run -q pipelines/normal-histogram.json --key-file "$w/key" --set input="$M/armadillo.off" \
  --set output="$w/hist.vtp" >/dev/null
$MM render -q -i "$w/hist.vtp" -o "$g/armadillo-normal-bins-histogram.png" --size 640x480
$MM attack -q simplify:50 noise:0.1 similarity --seed 4 -i "$w/camel.vtp" -o "$w/camel-attacked.vtp"
$MM extract -q --method geodesic-var --strength 0.7 --key-file "$w/key" -i "$w/camel-attacked.vtp" \
  --expect 0123456789abcdef --json >"$w/x.json"
$MM render -q --extract-json "$w/x.json" -o "$g/camel-geodesic-var-soft-after-attacks.png" --size 800x400
$MM embed -q --method surface-private --record "$w/s.json" --key-file "$w/key" --payload 0123456789abcdef \
  -i "$M/bunny00.off" -o "$w/bunny.vtp" --inspect "$w/bunny-inspect.vtp"
$MM render -q -i "$w/bunny.vtp" --reference "$M/bunny00.off" -o "$g/bunny00-surface-private-displacement.png" --size 640x480
$MM render -q -i "$w/bunny-inspect.vtp" --array SurfacePatch -o "$g/bunny00-surface-private-patches.png" --size 640x480
ls -la "$g"
