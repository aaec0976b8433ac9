# SPDX-License-Identifier: GPL-3.0-or-later
# meshmark run and the stages: shipped and hand-written pipelines, stage timings.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_run_pipeline() {
  cat >"$WORK/p.json" <<JSON
{ "name": "mine", "stages": [
  { "id": "r", "type": "read", "params": { "file": "$DATA/armadillo.off" } },
  { "id": "s", "type": "sanitize" },
  { "id": "e", "type": "cho-var-embed", "params": { "key": "\${key}", "payload": "\${payload}", "strength": 0.05 } },
  { "id": "n", "type": "similarity", "params": { "seed": 4 } },
  { "id": "x", "type": "cho-var-extract", "params": { "key": "\${key}", "strength": 0.05 } } ] }
JSON
  expect_exit 0 $MM run "$WORK/p.json" --key-file "$WORK/key" --set payload=a5a5a5a5a5a5a5a5 --json
  [ "$(json_field .extracted.x.payload)" = a5a5a5a5a5a5a5a5 ] || fail "run pipeline result"
  sed 's/"similarity"/"similarityy"/' "$WORK/p.json" >"$WORK/bad1.json"
  expect_exit 2 $MM run "$WORK/bad1.json" --key-file "$WORK/key" --set payload=a5a5a5a5a5a5a5a5
  grep -q "similarityy" "$WORK/err" || fail "unknown stage not named"
  sed 's/"seed": 4/"sead": 4/' "$WORK/p.json" >"$WORK/bad2.json"
  expect_exit 2 $MM run "$WORK/bad2.json" --key-file "$WORK/key" --set payload=a5a5a5a5a5a5a5a5
  grep -q "sead" "$WORK/err" || fail "unknown parameter not named"
  echo '{ not json' >"$WORK/bad3.json"
  expect_exit 2 $MM run "$WORK/bad3.json"
}

case_moment_align_pipeline() {
  # The alignment stage on its own: forward, then inverse, gives back the
  # input's coordinates.
  cat >"$WORK/align.json" <<'JSON'
{ "name": "align-and-back", "stages": [
  { "id": "r", "type": "read", "params": { "file": "${input}" } },
  { "id": "a", "type": "moment-align" },
  { "id": "w1", "type": "write", "params": { "file": "${aligned}" } },
  { "id": "b", "type": "moment-align", "input": "a", "params": { "inverse": true } },
  { "id": "w2", "type": "write", "params": { "file": "${back}" } } ] }
JSON
  expect_exit 0 $MM run "$WORK/align.json" --set input="$DATA/cow.off" \
    --set aligned="$WORK/aligned.vtp" --set back="$WORK/back.vtp"
  grep -q AlignmentMatrix "$WORK/aligned.vtp" || fail "aligned mesh lacks AlignmentMatrix"
  expect_exit 0 $MM compare "$DATA/cow.off" "$WORK/back.vtp" --json
  awk -v h="$(json_field .hausdorff_percent)" 'BEGIN { exit !(h < 1e-6) }' ||
    fail "inverse alignment is not the input (Hausdorff $(json_field .hausdorff_percent) %)"
}

case_geodesic_stages_pipeline() {
  # The method's steps as separate stages: distance from the key-driven
  # source, then strips; both arrays end up in the file.
  cat >"$WORK/strips.json" <<'JSON'
{ "name": "strips", "stages": [
  { "id": "r", "type": "read", "params": { "file": "${input}" } },
  { "id": "s", "type": "sanitize" },
  { "id": "d", "type": "geodesic-distance", "params": { "key": "${key}" } },
  { "id": "t", "type": "geodesic-strips", "params": { "strips": "16" } },
  { "id": "w", "type": "write", "params": { "file": "${output}" } } ] }
JSON
  expect_exit 0 $MM run "$WORK/strips.json" --key-file "$WORK/key" --set input="$DATA/cow.off" \
    --set output="$WORK/strips.vtp"
  grep -q GeodesicDistance "$WORK/strips.vtp" || fail "no GeodesicDistance array"
  grep -q StripId "$WORK/strips.vtp" || fail "no StripId array"
}

case_normal_consistency_pipeline() {
  # Benedens E1 as a stage: both rules run, the normals land in the file.
  for rule in connectivity centre; do
    cat >"$WORK/nc.json" <<JSON
{ "name": "nc", "stages": [
  { "id": "r", "type": "read", "params": { "file": "\${input}" } },
  { "id": "n", "type": "normal-consistency", "params": { "rule": "$rule" } },
  { "id": "w", "type": "write", "params": { "file": "\${output}" } } ] }
JSON
    expect_exit 0 $MM run "$WORK/nc.json" --set input="$DATA/cow.off" --set output="$WORK/nc.vtp"
    grep -q 'Name="Normals"' "$WORK/nc.vtp" || fail "$rule: no Normals cell array"
    grep -q OrientationFlipped "$WORK/nc.vtp" || fail "$rule: no OrientationFlipped"
  done
  sed -i 's/"rule": "centre"/"rule": "sideways"/' "$WORK/nc.json"
  expect_exit 2 $MM run "$WORK/nc.json" --set input="$DATA/cow.off" --set output="$WORK/nc.vtp"
}

case_normal_binning_pipeline() {
  # Benedens E2 as a stage after E1: BinId on the faces, the orientation
  # histogram (one arrow per bin) on port 1 with the key's bins marked.
  cat >"$WORK/nb.json" <<'JSON'
{ "name": "nb", "stages": [
  { "id": "r", "type": "read", "params": { "file": "${input}" } },
  { "id": "o", "type": "normal-consistency" },
  { "id": "b", "type": "normal-binning",
    "params": { "centres": "spread", "bins": "16", "radius": "22", "selected": "8", "key": "${key}" } },
  { "id": "w", "type": "write", "input": "b:0", "params": { "file": "${output}" } },
  { "id": "h", "type": "write", "input": "b:1", "params": { "file": "${hist}" } } ] }
JSON
  expect_exit 0 $MM run "$WORK/nb.json" --key-file "$WORK/key" --set input="$DATA/cow.off" \
    --set output="$WORK/nb.vtp" --set hist="$WORK/h.vtp"
  grep -q 'Name="BinId"' "$WORK/nb.vtp" || fail "no BinId cell array"
  for a in BinArea BinSelectedOrder BinEligible; do
    grep -q "Name=\"$a\"" "$WORK/h.vtp" || fail "histogram lacks $a"
  done
  grep -q 'NumberOfPoints="16"' "$WORK/h.vtp" || fail "histogram is not one point per bin"
}

case_stage_seconds_reported() {
  # --json gives each stage's own wall time; they add up to no more than the
  # whole run (a stage timed twice, or with the stages upstream, would).
  printf 'stage key' >"$WORK/k"
  expect_exit 0 $MM embed -i "$DATA/cow.off" -o "$WORK/m.vtp" --method geodesic-var \
    --key-file "$WORK/k" --payload 0123456789abcdef -q --json
  for s in reader sanitize embed writer; do
    jq -e ".stage_seconds.$s >= 0" "$WORK/out" >/dev/null || fail "no time for stage $s"
  done
  jq -e '.stage_seconds.embed > 0' "$WORK/out" >/dev/null || fail "embed took no time"
  jq -e '([.stage_seconds[]] | add) <= .seconds * 1.02 + 0.02' "$WORK/out" >/dev/null ||
    fail "stage times exceed the run: $(jq -c '[.stage_seconds, .seconds]' "$WORK/out")"
  expect_exit 0 $MM extract -i "$WORK/m.vtp" --method geodesic-var --key-file "$WORK/k" -q --json
  jq -e '.stage_seconds.extract > 0' "$WORK/out" >/dev/null || fail "extract: no stage time"
}

case_run_refuses_unused_variables() {
  # A --set the pipeline never uses (strength, which embed.json takes in
  # its options) was ignored and the run embedded at the default, exit 0:
  # now it is refused, naming the variables the pipeline does use.
  printf 'run key' >"$WORK/key"
  expect_exit 2 $MM run "$SRC/../pipelines/embed.json" --key-file "$WORK/key" --set input="$DATA/cow.off" \
    --set output="$WORK/o.vtp" --set method=cho-mean --set payload=00000000000000ff --set strength=-1
  grep -q "uses no variable 'strength'" "$WORK/err" || fail "no reason: $(cat "$WORK/err")"
  grep -q "options" "$WORK/err" || fail "the variables used are not named: $(cat "$WORK/err")"
  [ ! -e "$WORK/o.vtp" ] || fail "written"
  expect_exit 2 $MM run "$SRC/../pipelines/embed.json" --set key=secret --set input="$DATA/cow.off"
  grep -q -- "--key-file" "$WORK/err" || fail "--set key: $(cat "$WORK/err")"
  expect_exit 0 $MM run "$SRC/../pipelines/embed.json" --key-file "$WORK/key" --set input="$DATA/cow.off" \
    --set output="$WORK/o.vtp" --set method=cho-mean --set payload=00000000000000ff -q
}
