# SPDX-License-Identifier: GPL-3.0-or-later
# meshmark info, compare and render.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_info() {
  expect_exit 0 $MM info -i "$DATA/dragon_vrip_res3.ply.gz" --json
  for k in vertices faces closed boundary_edges nonmanifold_edges components duplicate_faces; do
    json_field ".$k" >/dev/null
    json_field ".sanitized.$k" >/dev/null
  done
  [ "$(json_field .nonmanifold_edges)" = 2094 ] || fail "non-manifold edge count"
  [ "$(json_field .duplicate_faces)" = 1254 ] || fail "duplicate face count"
  [ "$(json_field .sanitized.duplicate_faces)" = 0 ] || fail "duplicates left after sanitize"
  expect_exit 0 $MM info -i "$DATA/elephant-with-holes.off" --json
  [ "$(json_field .boundary_edges)" = 1353 ] || fail "boundary edges of elephant-with-holes"
  [ "$(json_field .closed)" = false ] || fail "elephant-with-holes is open"
  expect_exit 0 $MM info -i "$DATA/armadillo.off" --json
  [ "$(json_field .closed)" = true ] || fail "armadillo is closed"
  [ "$(json_field .components)" = 1 ] || fail "armadillo has one component"
  expect_exit 0 $MM info -i "$SRC/small/quad_cube.obj" --json
  [ "$(json_field .sanitized.faces)" = 12 ] || fail "quads not triangulated"
  expect_exit 0 $MM info -i "$SRC/small/dirty_square.off" --merge-points --json
  [ "$(json_field .sanitized.vertices)" = 4 ] || fail "dirty square after merge"
}

case_compare() {
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/armadillo.off" -o "$WORK/m.vtp"
  expect_exit 0 $MM compare "$DATA/armadillo.off" "$WORK/m.vtp" --json
  jq -e '.mrms_percent > 0.001 and .mrms_percent < 0.05' "$WORK/out" >/dev/null ||
    fail "MRMS of a cho-mean watermark out of range: $(cat "$WORK/out")"
  jq -e '.hausdorff_percent >= .mrms_percent' "$WORK/out" >/dev/null || fail "Hausdorff < MRMS"
  expect_exit 0 $MM compare "$DATA/armadillo.off" "$DATA/armadillo.off" --json
  jq -e '.mrms_percent < 1e-9' "$WORK/out" >/dev/null || fail "identical meshes not at distance 0"
  expect_exit 3 $MM compare "$DATA/armadillo.off" "$SRC/bad/empty.off"
}

case_render() {
  # Pictures of a mark, offscreen (under xvfb-run when there is no display).
  unset DISPLAY
  expect_exit 0 $MM embed --method geodesic-var --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/elephant.off" -o "$WORK/m.vtp" --inspect "$WORK/i.vtp"
  expect_exit 0 $MM render -i "$WORK/m.vtp" --reference "$DATA/elephant.off" -o "$WORK/d.png" --size 640x480
  [ "$(png_size "$WORK/d.png")" = 640x480 ] || fail "displacement picture size $(png_size "$WORK/d.png")"
  expect_exit 0 $MM render -i "$WORK/i.vtp" --array StripId -o "$WORK/s.png"
  [ "$(png_size "$WORK/s.png")" = 1024x768 ] || fail "strip picture size"
  expect_exit 0 $MM attack noise:0.3 --seed 2 -i "$WORK/m.vtp" -o "$WORK/a.vtp"
  $MM extract --method geodesic-var --key-file "$WORK/key" -i "$WORK/a.vtp" --expect 0123456789abcdef \
    --json >"$WORK/x.json" 2>/dev/null || fail "extract for the bar chart"
  expect_exit 0 $MM render --extract-json "$WORK/x.json" -o "$WORK/b.png" --size 800x400
  [ "$(png_size "$WORK/b.png")" = 800x400 ] || fail "bar chart size"
  # A picture is no blank page: the mesh in colour on white, a title and a
  # colour bar's labels, by its pixels.
  /usr/bin/python3 "$SRC/../tests/paraview/check_pictures.py" "$WORK/d.png" "$WORK/s.png" ||
    fail "the displacement or strip picture fails its pixel check"
  # An attacked copy (simplified, noised, turned, moved, scaled) is
  # registered onto its reference before its distance is drawn; a copy of
  # another model does not register, and is refused.
  expect_exit 0 $MM attack simplify:50 noise:0.1 similarity --seed 4 -i "$WORK/m.vtp" -o "$WORK/sim.vtp"
  expect_exit 0 $MM render -i "$WORK/sim.vtp" --reference "$DATA/elephant.off" -o "$WORK/r.png" --size 640x480
  /usr/bin/python3 "$SRC/../tests/paraview/check_pictures.py" "$WORK/r.png" ||
    fail "the registered copy's picture fails its pixel check"
  expect_exit 3 $MM render -i "$WORK/sim.vtp" --reference "$DATA/cow.off" -o "$WORK/n.png"
  grep -q "does not register onto it" "$WORK/err" || fail "a copy of another model was not refused clearly"
  expect_exit 0 $MM run "$SRC/../pipelines/normal-histogram.json" --key-file "$WORK/key" \
    --set input="$DATA/elephant.off" --set output="$WORK/h.vtp" --set selected=16
  expect_exit 0 $MM render -i "$WORK/h.vtp" -o "$WORK/h.png" --size 400x300
  [ "$(png_size "$WORK/h.png")" = 400x300 ] || fail "histogram picture size"
  expect_exit 2 $MM render -i "$WORK/i.vtp" --array NoSuchArray -o "$WORK/n.png"
  grep -q "StripId" "$WORK/err" || fail "a missing array is not answered with the arrays there"
  expect_exit 2 $MM render -i "$WORK/i.vtp" -o "$WORK/n.jpg"
  expect_exit 3 $MM render --extract-json "$DATA/cow.off" -o "$WORK/n.png"
  for bad in lines.vtk pointcloud.off nan.off truncated.ply garbage.vtp; do
    expect_exit 3 $MM render -i "$SRC/bad/$bad" -o "$WORK/n.png"
  done
  [ ! -e "$WORK/n.png" ] || fail "a refused picture was written"
}
