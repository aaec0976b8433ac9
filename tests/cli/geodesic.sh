# SPDX-License-Identifier: GPL-3.0-or-later
# The geodesic methods through the command (filters/geodesic).
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_geodesic_round_trip() {
  # The geodesic methods through the command: clean copy, then a copy in
  # another pose and vertex order; the output carries no trace, the
  # inspection file has the strip diagnostics.
  for m in geodesic-mean geodesic-var geodesic-robust; do
    expect_exit 0 $MM embed --method $m --key-file "$WORK/key" --payload 0123456789abcdef \
      -i "$DATA/bunny00.off" -o "$WORK/g.vtp" --inspect "$WORK/gi.vtp" --json
    json_field .unreached_bits >/dev/null
    expect_exit 0 $MM extract --method $m --key-file "$WORK/key" -i "$WORK/g.vtp" \
      --expect 0123456789abcdef --json
    [ "$(json_field .ber)" = 0 ] || fail "$m: BER $(json_field .ber) on the clean copy"
    expect_exit 0 $MM attack similarity reorder --seed 5 -i "$WORK/g.vtp" -o "$WORK/gs.vtp"
    expect_exit 0 $MM extract --method $m --key-file "$WORK/key" -i "$WORK/gs.vtp" \
      --expect 0123456789abcdef --json
    [ "$(json_field .ber)" = 0 ] || fail "$m: BER $(json_field .ber) after similarity + reorder"
    for word in StripId GeodesicDistance Displacement Watermark geodesic; do
      grep -q "$word" "$WORK/g.vtp" && fail "$m: watermarked file mentions $word"
    done
    for word in StripId GeodesicDistance DisplacementMagnitude; do
      grep -q "$word" "$WORK/gi.vtp" || fail "$m: inspection file lacks $word"
    done
  done
  true
}

case_geodesic_deterministic() {
  for t in 1 2; do
    expect_exit 0 $MM embed --method geodesic-var --threads $t --key-file "$WORK/key" \
      --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/t$t.vtp"
  done
  cmp -s "$WORK/t1.vtp" "$WORK/t2.vtp" || fail "1 and 2 threads give different files"
}

case_geodesic_strength_limits() {
  # ProMean's strip mean is 1/2 +- alpha (alpha < 0.5); ProVar's second
  # moment is 1/3 +- alpha/3, so it takes strengths up to 0.98.
  expect_exit 2 $MM embed --method geodesic-mean --strength 0.6 --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/g.vtp"
  grep -qF "(0, 0.49]" "$WORK/err" || fail "no reason given for geodesic-mean 0.6"
  expect_exit 2 $MM embed --method geodesic-var --strength 0.99 --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/g.vtp"
  grep -qF "(0, 0.98]" "$WORK/err" || fail "no reason given for geodesic-var 0.99"
  [ ! -e "$WORK/g.vtp" ] || fail "a refused embedding left an output"
  expect_exit 0 $MM embed --method geodesic-var --strength 0.7 --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/camel.off" -o "$WORK/g.vtp" --json
  [ "$(json_field .unreached_bits)" = 0 ] || fail "geodesic-var at 0.7 left strips unreached"
  expect_exit 0 $MM extract --method geodesic-var --strength 0.7 --key-file "$WORK/key" \
    -i "$WORK/g.vtp" --expect 0123456789abcdef --json
  [ "$(json_field .ber)" = 0 ] || fail "geodesic-var at 0.7: BER $(json_field .ber)"
  jq -e '[.soft[] | fabs] | add / length > 0.5' "$WORK/out" >/dev/null ||
    fail "geodesic-var at 0.7: soft values far below the strength"
}

case_geodesic_private() {
  # The private geodesic method: the record written at embedding, the
  # clean copy read exactly, a copy cropped by 30 % in its own pose and a
  # copy in another pose after QEM 50 % and noise read through the record
  # (the blind reading loses both crops); the record is refused with
  # another key or once edited, and required.
  local P=0123456789abcdef K=(--key-file "$WORK/key") R=(--record "$WORK/gp.json")
  expect_exit 0 $MM embed --method geodesic-private "${K[@]}" "${R[@]}" --payload $P \
    -i "$DATA/bunny00.off" -o "$WORK/gp.vtp" --json
  [ "$(json_field .unreached_bits)" = 0 ] || fail "unreached bits"
  jq -e '.format == "meshmark-geodesic-private-record" and (.sources | length) == 2 and
    (.mac | length) > 0' "$WORK/gp.json" >/dev/null || fail "no record"
  grep -q "cli test key" "$WORK/gp.json" && fail "the record holds the key"
  expect_exit 0 $MM extract --method geodesic-private "${K[@]}" "${R[@]}" -i "$WORK/gp.vtp" \
    --expect $P --json
  [ "$(json_field .ber)" = 0 ] || fail "BER $(json_field .ber) on the clean copy"
  [ "$(json_field .num_bits)" = 64 ] || fail "N is not the record's"
  expect_exit 0 $MM attack crop:30 --seed 3 -i "$WORK/gp.vtp" -o "$WORK/gpc.vtp"
  expect_exit 0 $MM extract --method geodesic-private "${K[@]}" "${R[@]}" -i "$WORK/gpc.vtp" \
    --expect $P --json
  [ "$(json_field .ber)" = 0 ] || fail "BER $(json_field .ber) after crop 30"
  [ "$(json_field .registration.regions_read)" -ge 1 ] || fail "no region read"
  expect_exit 0 $MM attack simplify:50 noise:0.1 similarity --seed 2 -i "$WORK/gp.vtp" -o "$WORK/gps.vtp"
  expect_exit 0 $MM extract --method geodesic-private "${K[@]}" "${R[@]}" -i "$WORK/gps.vtp" \
    --expect $P --json
  awk -v b="$(json_field .ber)" 'BEGIN { exit !(b <= 0.05) }' || fail "BER $(json_field .ber) after the chain"
  printf 'another key' >"$WORK/k2"
  expect_exit 3 $MM extract --method geodesic-private --key-file "$WORK/k2" "${R[@]}" -i "$WORK/gp.vtp"
  grep -q "authenticate" "$WORK/err" || fail "no MAC reason for another key"
  sed 's/"bits": 64/"bits": 63/' "$WORK/gp.json" >"$WORK/gp2.json"
  expect_exit 3 $MM extract --method geodesic-private "${K[@]}" --record "$WORK/gp2.json" -i "$WORK/gp.vtp"
  head -c 300 "$WORK/gp.json" >"$WORK/gp3.json"
  expect_exit 3 $MM extract --method geodesic-private "${K[@]}" --record "$WORK/gp3.json" -i "$WORK/gp.vtp"
  expect_exit 2 $MM extract --method geodesic-private "${K[@]}" -i "$WORK/gp.vtp"
  expect_exit 2 $MM embed --method geodesic-private "${K[@]}" --payload $P -i "$DATA/bunny00.off" -o "$WORK/x.vtp"
  [ ! -e "$WORK/x.vtp" ] || fail "an embedding without --record wrote its output"
}
