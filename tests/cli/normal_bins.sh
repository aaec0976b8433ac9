# SPDX-License-Identifier: GPL-3.0-or-later
# The normal-bins method through the command (filters/normal_bins).
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_normal_bins_round_trip() {
  # The private method through the command: embed writes the record, the
  # copy is read back clean and in another pose and vertex order; no trace
  # in the output, the diagnostics in the inspection file.
  expect_exit 0 $MM embed --method normal-bins --record "$WORK/r.json" --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/camel.off" -o "$WORK/n.vtp" --inspect "$WORK/ni.vtp" --json
  [ "$(json_field .unreached_bits)" = 0 ] || fail "unreached bits at embedding"
  jq -e '.format == "meshmark-normal-bins-record" and (.bins | length) == 100 and (.mac | length) == 64' \
    "$WORK/r.json" >/dev/null || fail "record lacks its bins or MAC"
  grep -q "cli test key" "$WORK/r.json" && fail "the record holds the key"
  expect_exit 0 $MM extract --method normal-bins --record "$WORK/r.json" --key-file "$WORK/key" \
    -i "$WORK/n.vtp" --expect 0123456789abcdef --json
  [ "$(json_field .ber)" = 0 ] || fail "BER $(json_field .ber) on the clean copy"
  expect_exit 0 $MM attack similarity reorder --seed 9 -i "$WORK/n.vtp" -o "$WORK/ns.vtp"
  expect_exit 0 $MM extract --method normal-bins --record "$WORK/r.json" --key-file "$WORK/key" \
    -i "$WORK/ns.vtp" --expect 0123456789abcdef --json
  [ "$(json_field .ber)" = 0 ] || fail "BER $(json_field .ber) after similarity + reorder"
  json_field .registration.residual_percent >/dev/null
  # N comes from the record when --bits is not given.
  expect_exit 0 $MM embed --method normal-bins --record "$WORK/r16.json" --key-file "$WORK/key" \
    --bits 16 --payload 1234 -i "$DATA/camel.off" -o "$WORK/n16.vtp"
  expect_exit 0 $MM extract --method normal-bins --record "$WORK/r16.json" --key-file "$WORK/key" \
    -i "$WORK/n16.vtp" --expect 1234 --json
  [ "$(json_field .num_bits)" = 16 ] || fail "N not taken from the record"
  [ "$(json_field .ber)" = 0 ] || fail "16 bits: BER $(json_field .ber)"
  for word in BinId BitIndex Displacement normal-bins; do
    grep -q "$word" "$WORK/n.vtp" && fail "watermarked file mentions $word"
  done
  for word in BinId BitIndex DisplacementMagnitude; do
    grep -q "$word" "$WORK/ni.vtp" || fail "inspection file lacks $word"
  done
  true
}

case_normal_bins_bad_records() {
  expect_exit 0 $MM embed --method normal-bins --record "$WORK/r.json" --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/n.vtp"
  # No record option, a missing, truncated or edited record, another key,
  # a mesh that is not the marked one: a clear error and no bits.
  expect_exit 2 $MM extract --method normal-bins --key-file "$WORK/key" -i "$WORK/n.vtp"
  grep -q -- "--record" "$WORK/err" || fail "no hint at --record"
  expect_exit 3 $MM extract --method normal-bins --record "$WORK/none.json" --key-file "$WORK/key" \
    -i "$WORK/n.vtp" --json
  grep -q "cannot open" "$WORK/err" || fail "missing record: $(cat "$WORK/err")"
  head -c 3000 "$WORK/r.json" >"$WORK/t.json"
  expect_exit 3 $MM extract --method normal-bins --record "$WORK/t.json" --key-file "$WORK/key" \
    -i "$WORK/n.vtp" --json
  grep -q "truncated" "$WORK/err" || fail "truncated record: $(cat "$WORK/err")"
  jq '.bins[0].radius = 0.2' "$WORK/r.json" >"$WORK/e.json"
  expect_exit 3 $MM extract --method normal-bins --record "$WORK/e.json" --key-file "$WORK/key" \
    -i "$WORK/n.vtp" --json
  grep -q "does not authenticate" "$WORK/err" || fail "edited record: $(cat "$WORK/err")"
  [ -s "$WORK/out" ] && fail "output on stdout despite the error"
  MESHMARK_KEY="another key" expect_exit 3 $MM extract --method normal-bins --record "$WORK/r.json" \
    -i "$WORK/n.vtp"
  expect_exit 3 $MM extract --method normal-bins --record "$WORK/r.json" --key-file "$WORK/key" \
    -i "$DATA/elephant.off"
  grep -q "does not match the record" "$WORK/err" || fail "foreign mesh: $(cat "$WORK/err")"
  # ... unless asked to read any copy: then bits, not an error.
  expect_exit 0 $MM extract --method normal-bins --record "$WORK/r.json" --key-file "$WORK/key" \
    -i "$DATA/elephant.off" --max-residual 100 --json
  [ "$(json_field '.bits | length')" = 64 ] || fail "--max-residual 100 gave no bits"
  # The record must not overwrite the input or the output.
  expect_exit 2 $MM embed --method normal-bins --record "$WORK/n2.vtp" --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/n2.vtp"
  [ -e "$WORK/n2.vtp" ] && fail "a refused embedding left a file"
  expect_exit 2 $MM embed --method cho-mean --record "$WORK/x.json" --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/n3.vtp"
  true
}

case_normal_bins_deterministic() {
  # Vertices are optimised in parallel groups that share no face: the
  # thread count changes neither the mesh nor the record.
  for t in 1 2; do
    expect_exit 0 $MM embed --method normal-bins --threads $t --record "$WORK/r$t.json" \
      --key-file "$WORK/key" --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/t$t.vtp"
  done
  cmp -s "$WORK/t1.vtp" "$WORK/t2.vtp" || fail "1 and 2 threads give different meshes"
  cmp -s "$WORK/r1.json" "$WORK/r2.json" || fail "1 and 2 threads give different records"
}
