# SPDX-License-Identifier: GPL-3.0-or-later
# meshmark trace: the records it reads checked, the evidence it writes.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_trace_records_checked() {
  # A private method's trace reads each model's records only when their
  # sha256 is the registry's: a deleted, replaced or hostile first record
  # is skipped for the next and reported; with none left, the trace fails
  # naming them.
  mkdir -p "$WORK/p/cat"; cp "$DATA/camel.off" "$WORK/p/cat/"; head -c 32 /dev/urandom >"$WORK/p/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": ["ann", "ben", "cat"], "method": "surface-private" }' >"$WORK/p/job.json"
  expect_exit 0 $MM batch "$WORK/p/job.json" -q
  local reg="$WORK/p/out/registry.sqlite" k="$WORK/p/key.bin" d="$WORK/p/out/cat/camel.off"
  expect_exit 0 $MM attack noise:0.05 --seed 4 -i "$d/ben.off" -o "$WORK/s.off" -q
  expect_exit 0 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$k" --json
  [ "$(json_field .licensee)" = ben ] || fail "trace: $(cat "$WORK/out")"
  cp "$d/ann.record.json" "$WORK/ann.record.json"
  # The first record deleted: the others read it.
  rm "$d/ann.record.json"
  expect_exit 0 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$k" --json
  [ "$(json_field .licensee)" = ben ] || fail "ann's record deleted: $(cat "$WORK/out")"
  jq -e '.skipped | map(select(test("ann.record.json.*missing"))) | length == 1' "$WORK/out" >/dev/null ||
    fail "the missing record is not reported: $(jq -c .skipped "$WORK/out")"
  # Replaced by another licensee's record, by a hostile file.
  cp "$d/cat.record.json" "$d/ann.record.json"
  expect_exit 0 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$k" --json
  [ "$(json_field .licensee)" = ben ] || fail "ann's record replaced"
  jq -e '.skipped | map(select(test("not the registered record"))) | length == 1' "$WORK/out" >/dev/null ||
    fail "the replaced record is not reported: $(jq -c .skipped "$WORK/out")"
  python3 -c 'print("[" * 100000 + "]" * 100000)' >"$d/ann.record.json"
  expect_exit 0 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$k" --json
  [ "$(json_field .licensee)" = ben ] || fail "a hostile first record"
  # None left: a failure that names them (the batch's trace job too).
  rm "$d/ann.record.json" "$d/cat.record.json"; echo '{}' >"$d/ben.record.json"
  expect_exit 3 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$k" --json
  grep -q "no owner's record of cat/camel.off" "$WORK/err" || fail "no record left: $(cat "$WORK/err")"
  grep -q "ben.record.json" "$WORK/err" || fail "the records are not named: $(cat "$WORK/err")"
  mkdir -p "$WORK/p/s"; cp "$WORK/s.off" "$WORK/p/s/"
  printf '{ "kind": "trace", "inputs": ["s/*"], "out": "t", "registry": "out/registry.sqlite", "key_file": "key.bin" }' >"$WORK/p/t.json"
  expect_exit 5 $MM batch "$WORK/p/t.json" -q --json
  [ "$(json_field .failed)" = 1 ] || fail "trace job: $(cat "$WORK/out")"
}

case_trace_evidence() {
  # trace --evidence DIR: what an accusation rests on, for a third party,
  # and a command that reproduces it.
  evidence_job "$WORK/e" '["ann", "ben", "cat"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q
  local reg="$WORK/e/out/registry.sqlite" k="$WORK/e/key.bin" head
  head=$($MM registry head --registry "$reg" --key-file "$k")
  expect_exit 0 $MM attack noise:0.05 --seed 3 -i "$WORK/e/out/cat/cow.off/ben.off" -o "$WORK/s.off" -q
  expect_exit 0 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$k" --evidence "$WORK/ev" --json
  [ "$(json_field .licensee)" = ben ] || fail "trace: $(cat "$WORK/out")"
  local ev="$WORK/ev/evidence.json"
  [ -s "$ev" ] && [ -s "$WORK/ev/README.md" ] || fail "no evidence written"
  [ "$(jq -r .suspect_sha256 "$ev")" = "$(sha "$WORK/s.off")" ] || fail "evidence: suspect sha256"
  [ "$(jq -r .registry_head "$ev")" = "$head" ] || fail "evidence: head"
  jq -e '(.scores | length) == 3 and ([.readings[].hypotheses] | add) == .hypotheses and
    (.readings[0].soft[0] | length) == 64 and (.registry_rows.copies | length) == 3 and
    (.scores[0].licensee == "ben") and (.reproduce | test("--expect-head"))' "$ev" >/dev/null ||
    fail "evidence: $(jq -c 'del(.readings)' "$ev")"
  grep -q "Accused: \*\*ben\*\*" "$WORK/ev/README.md" || fail "README: $(cat "$WORK/ev/README.md")"
  ! grep -qaF "$(od -An -tx1 "$k" | tr -d ' \n')" "$ev" || fail "the key's hex is in the evidence"
  # The reproduction command gives the same accusation and p-value.
  local cmd; cmd=$(jq -r .reproduce "$ev")
  eval "${cmd/meshmark/$MM}" >"$WORK/again.json" || fail "the reproduction command failed: $cmd"
  [ "$(jq -r .licensee "$WORK/again.json")" = ben ] || fail "reproduced: $(cat "$WORK/again.json")"
  [ "$(jq .false_accusation "$WORK/again.json")" = "$(jq .false_accusation "$ev")" ] || fail "reproduced p differs"
  # A private method's evidence names the record read and its sha256.
  mkdir -p "$WORK/p/cat"; cp "$DATA/camel.off" "$WORK/p/cat/"; head -c 32 /dev/urandom >"$WORK/p/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": ["ann", "ben"], "method": "surface-private" }' >"$WORK/p/job.json"
  expect_exit 0 $MM batch "$WORK/p/job.json" -q
  expect_exit 0 $MM trace -i "$WORK/p/out/cat/camel.off/ann.off" --registry "$WORK/p/out/registry.sqlite" \
    --key-file "$WORK/p/key.bin" --evidence "$WORK/pev" --json
  local rec; rec=$(jq -r '.readings[0].record' "$WORK/pev/evidence.json")
  [ "$(jq -r '.readings[0].record_sha256' "$WORK/pev/evidence.json")" = "$(sha "$rec")" ] || fail "record sha256"
  expect_exit 2 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$k" --evidence "$WORK/s.off"
}
