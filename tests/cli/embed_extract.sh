# SPDX-License-Identifier: GPL-3.0-or-later
# meshmark embed and extract: payloads, messages, error correction, strength targets.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_embed_extract_json() {
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/elephant.off" -o "$WORK/m.vtp" --json
  jq -e . "$WORK/out" >/dev/null || fail "embed --json stdout is not pure JSON"
  json_field .vertex_rms_displacement_percent >/dev/null
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/key" --bits 64 -i "$WORK/m.vtp" --json
  jq -e . "$WORK/out" >/dev/null || fail "extract --json stdout is not pure JSON"
  [ "$(json_field .payload)" = 0123456789abcdef ] || fail "payload not recovered"
  [ "$(json_field .bits)" = "0000000100100011010001010110011110001001101010111100110111101111" ] ||
    fail "raw bits differ"
  [ "$(json_field '.soft | length')" = 64 ] || fail "soft is not 64 values"
  jq -e '.soft | all(. > 0.5 or . < -0.5)' "$WORK/out" >/dev/null || fail "soft values not near +-1"
  json_field .version >/dev/null
}

case_text_message_and_env_key() {
  export MESHMARK_KEY="environment key"
  expect_exit 0 $MM embed --method cho-var --message "Hi!" -i "$DATA/man.off" -o "$WORK/m.ply"
  expect_exit 0 $MM extract --method cho-var --bits 64 -i "$WORK/m.ply" --json
  [ "$(json_field .payload)" = "4869210000000000" ] || fail "message 'Hi!' not recovered"
  unset MESHMARK_KEY
  expect_exit 2 $MM extract --method cho-var -i "$WORK/m.ply"
  grep -q "no key" "$WORK/err" || fail "missing-key message"
}

case_ecc() {
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --ecc --bits 172 --strength 0.04 \
    --payload fedcba9876543210 -i "$DATA/armadillo.off" -o "$WORK/m.vtp"
  expect_exit 0 $MM attack noise:0.1 --seed 3 -i "$WORK/m.vtp" -o "$WORK/n.vtp"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/key" --ecc --bits 172 --strength 0.04 \
    -i "$WORK/n.vtp" --json --expect fedcba9876543210
  [ "$(json_field .decoded_ok)" = true ] || fail "ECC did not decode"
  [ "$(json_field .payload)" = fedcba9876543210 ] || fail "ECC payload wrong"
}

case_payload_errors() {
  expect_exit 2 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123 \
    -i "$DATA/cow.off" -o "$WORK/m.vtp"
  grep -q "hex digits" "$WORK/err" || fail "length mismatch message"
  expect_exit 2 $MM embed --method cho-mean --key-file "$WORK/key" --bits 62 \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/m.vtp"
  grep -q "unused low" "$WORK/err" || fail "unused-bits message"
  expect_exit 2 $MM embed --method cho-mean --key-file "$WORK/key" --payload xyz0123456789abc \
    -i "$DATA/cow.off" -o "$WORK/m.vtp"
  [ ! -e "$WORK/m.vtp" ] || fail "output written despite an error"
}

case_message_round_trip() {
  # A text through the main job's chain (geodesic-robust, 172 bits with
  # error correction; simplify 50 %, noise 0.1 %, a similarity): the
  # extraction gives the text back, decoded_ok, and --expect-message the
  # BER; a hex payload that is no text reads as message null.
  local mark=(--method geodesic-robust --ecc --bits 172 --key-file "$WORK/key")
  expect_exit 0 $MM embed "${mark[@]}" --message "MeshMark" -i "$DATA/bunny00.off" -o "$WORK/t.vtp"
  expect_exit 0 $MM attack simplify:50 noise:0.1 similarity --seed 1 -i "$WORK/t.vtp" -o "$WORK/ta.vtp"
  expect_exit 0 $MM extract "${mark[@]}" -i "$WORK/ta.vtp" --expect-message "MeshMark" --json
  [ "$(json_field .message)" = MeshMark ] || fail "message read: $(json_field .message)"
  [ "$(json_field .decoded_ok)" = true ] || fail "not decoded"
  [ "$(json_field .payload_ok)" = true ] || fail "payload_ok false"
  awk -v b="$(json_field .ber)" 'BEGIN { exit !(b <= 0.1) }' || fail "BER $(json_field .ber)"
  expect_exit 0 $MM extract "${mark[@]}" -i "$WORK/ta.vtp"
  grep -qF 'message: "MeshMark"' "$WORK/out" || fail "the human output lacks the message"
  # Too long for the 64 payload bits, and with --expect: refused.
  expect_exit 2 $MM extract "${mark[@]}" -i "$WORK/ta.vtp" --expect-message "MeshMark!"
  grep -q "expect-message" "$WORK/err" || fail "no reason for the long message"
  expect_exit 2 $MM extract "${mark[@]}" -i "$WORK/ta.vtp" --expect-message a --expect 00
  # Raw bytes (a control character) are no message.
  expect_exit 0 $MM embed --method geodesic-var --key-file "$WORK/key" --payload 01ffffffffffffff \
    -i "$DATA/cow.off" -o "$WORK/h.vtp"
  expect_exit 0 $MM extract --method geodesic-var --key-file "$WORK/key" -i "$WORK/h.vtp" --json
  [ "$(jq -r .message "$WORK/out")" = null ] || fail "a binary payload read as text"
  local cafe; cafe=$(printf 'caf\xc3\xa9')
  expect_exit 0 $MM embed --method geodesic-var --key-file "$WORK/key" --message "$cafe" \
    -i "$DATA/cow.off" -o "$WORK/u.vtp"
  expect_exit 0 $MM extract --method geodesic-var --key-file "$WORK/key" -i "$WORK/u.vtp" --json
  [ "$(json_field .message)" = "$cafe" ] || fail "UTF-8 text read as $(json_field .message)"
}

case_target_mrms() {
  expect_exit 0 $MM embed --method cho-var --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/bunny00.off" -o "$WORK/m.vtp" --target-mrms 0.02 --json
  local s; s=$(json_field .strength)
  expect_exit 0 $MM compare "$DATA/bunny00.off" "$WORK/m.vtp" --json
  jq -e '.mrms_percent <= 0.02 and .mrms_percent >= 0.018' "$WORK/out" >/dev/null ||
    fail "calibrated MRMS not just under 0.02 %: $(jq .mrms_percent "$WORK/out")"
  expect_exit 0 $MM extract --method cho-var --key-file "$WORK/key" --strength "$s" -i "$WORK/m.vtp" \
    --expect 0123456789abcdef --json
  [ "$(json_field .ber)" = 0 ] || fail "calibrated mark not extracted"
}

case_tiny_mesh() {
  # A mesh scaled by 1e-300: its squared lengths underflow to 0, so cho-mean
  # embedded with exit 0 a copy that read back at BER 0.5. Refused on
  # reading; 1e-29 still round-trips.
  local sc
  for sc in 1e-300 1e-29; do
    awk -v s=$sc 'NF == 0 { next } k == 0 { print; k = 1; next } k == 1 { print; nv = $1; k = 2; next }
      nv > 0 { printf "%.17g %.17g %.17g\n", $1 * s, $2 * s, $3 * s; nv--; next } { print }' \
      "$DATA/cow.off" >"$WORK/t.off"
    if [ $sc = 1e-300 ]; then
      expect_exit 3 $MM embed -q --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
        -i "$WORK/t.off" -o "$WORK/t.vtp"
      grep -q "would underflow" "$WORK/err" || fail "tiny mesh: $(cat "$WORK/err")"
    else
      expect_exit 0 $MM embed -q --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
        -i "$WORK/t.off" -o "$WORK/t.vtp"
      expect_exit 0 $MM extract -q --method cho-mean --key-file "$WORK/key" -i "$WORK/t.vtp" \
        --expect 0123456789abcdef --json
      [ "$(jq -r .ber "$WORK/out")" = 0 ] || fail "1e-29: $(cat "$WORK/out")"
    fi
  done
}
