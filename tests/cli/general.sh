# SPDX-License-Identifier: GPL-3.0-or-later
# The command as a whole: help, keys and where they may appear, determinism, JSON,
# the descriptions every front end reads, the pinned outputs.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_help() {
  for sub in "" embed extract info run attack compare; do
    expect_exit 0 $MM $sub --help
    grep -q "Usage" "$WORK/out" || fail "no usage text for '$sub --help'"
  done
  expect_exit 2 $MM
  expect_exit 2 $MM embed --bogus-option
  expect_exit 2 $MM frobnicate
}

case_key_on_command_line_warns() {
  expect_exit 0 $MM embed --method cho-mean --key visible --payload 00000000000000ff \
    -i "$DATA/cow.off" -o "$WORK/m.vtp"
  grep -qi "visible to other users" "$WORK/err" || fail "no warning for --key"
  # The key file's trailing newline is stripped: the same key as --key.
  printf 'visible\n' >"$WORK/k2"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/k2" -i "$WORK/m.vtp" --json
  [ "$(json_field .payload)" = 00000000000000ff ] || fail "key file and --key differ"
}

case_key_sources() {
  # A stage reads its key from a key file (a state file then saves only the
  # name), as the command reads --key-file; without any key a pipeline is
  # refused, not run with an empty key.
  expect_exit 0 $MM embed --method geodesic-var --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/cow.off" -o "$WORK/cmd.vtp"
  cat >"$WORK/p.json" <<JSON
{ "stages": [
  { "id": "r", "type": "read", "params": { "file": "$DATA/cow.off" } },
  { "id": "s", "type": "sanitize" },
  { "id": "e", "type": "geodesic-var-embed",
    "params": { "key_file": "$WORK/key", "payload": "0123456789abcdef" } },
  { "id": "w", "type": "write", "input": "e:0", "params": { "file": "$WORK/run.vtp" } } ] }
JSON
  expect_exit 0 $MM run "$WORK/p.json"
  cmp -s "$WORK/cmd.vtp" "$WORK/run.vtp" || fail "key_file and --key-file give different marks"
  sed 's/"key_file": "[^"]*", //' "$WORK/p.json" >"$WORK/nokey.json"
  rm -f "$WORK/run.vtp"
  expect_exit 2 $MM run "$WORK/nokey.json"
  grep -q "key" "$WORK/err" || fail "a pipeline without a key is not refused for it"
  [ ! -e "$WORK/run.vtp" ] || fail "a pipeline without a key wrote its output"
  MESHMARK_KEY="cli test key" expect_exit 0 $MM run "$WORK/nokey.json"
  cmp -s "$WORK/cmd.vtp" "$WORK/run.vtp" || fail "MESHMARK_KEY and --key-file give different marks"
  sed "s#\"key_file\": \"[^\"]*\"#\"key_file\": \"$WORK/missing\"#" "$WORK/p.json" >"$WORK/badkey.json"
  expect_exit 3 $MM run "$WORK/badkey.json"
  grep -q "missing" "$WORK/err" || fail "an unreadable key file is not named"
}

case_key_never_written() {
  # A random 32-byte key must not appear, as raw bytes, hex or base64, in
  # any output, record, inspect file, report or message.
  head -c 32 /dev/urandom >"$WORK/rkey"
  local K="--key-file $WORK/rkey" out="$WORK/k"; mkdir -p "$out"
  for m in cho-mean cho-var geodesic-mean geodesic-var geodesic-robust; do
    expect_exit 0 $MM embed --method $m $K --payload 0123456789abcdef -i "$DATA/elephant.off" \
      -o "$out/$m.vtk" --inspect "$out/$m-inspect.vtk" --json
    cp "$WORK/out" "$out/$m-embed.json"; cp "$WORK/err" "$out/$m-embed.err"
    expect_exit 0 $MM extract --method $m $K -i "$out/$m.vtk" --inspect "$out/$m-x.vtk" \
      --expect 0123456789abcdef --json
    cp "$WORK/out" "$out/$m-extract.json"; cp "$WORK/err" "$out/$m-extract.err"
  done
  expect_exit 0 $MM embed --method normal-bins $K --payload 0123456789abcdef -i "$DATA/elephant.off" \
    -o "$out/nb.off" --record "$out/nb.json" --inspect "$out/nb-inspect.vtk" --json
  cp "$WORK/out" "$out/nb-embed.json"
  expect_exit 0 $MM extract --method normal-bins $K --record "$out/nb.json" -i "$out/nb.off" --json
  cp "$WORK/out" "$out/nb-extract.json"
  # Another key is refused by the record's MAC, with no bits read.
  expect_exit 3 $MM extract --method normal-bins --key-file "$WORK/key" --record "$out/nb.json" \
    -i "$out/nb.off" --json
  [ ! -s "$WORK/out" ] || fail "a wrong key read bits from the record"
  cat >"$out/bench.json" <<JSON
{ "name": "hygiene", "trials": 1, "samples": 20000, "mesh_dir": "$DATA", "meshes": ["elephant.off"],
  "methods": ["cho-mean"], "attacks": [{"name": "noise", "levels": ["0.10"]}],
  "key_file": "$WORK/rkey", "operating_points": [ { "name": "g", "metric": "mrms", "target": 0.05 } ] }
JSON
  expect_exit 0 $MM bench "$out/bench.json" --out "$out/bench" -q
  python3 - "$WORK/rkey" "$out" <<'PY' || fail "the key was found in an output"
import base64, os, sys
key = open(sys.argv[1], 'rb').read()
needles = [key, key.hex().encode(), key.hex().upper().encode(), base64.b64encode(key),
           base64.b64encode(key).rstrip(b'=')]
# The search itself finds a key written in each encoding.
for n in needles:
    assert any(m in b"xx" + n + b"yy" for m in needles)
found = []
for root, _, files in os.walk(sys.argv[2]):
    for f in files:
        data = open(os.path.join(root, f), 'rb').read()
        found += [f for n in needles if n in data]
if found:
    print("key found in", sorted(set(found)), file=sys.stderr)
    sys.exit(1)
PY
}

case_key_only_in_key_parameters() {
  # ${key} expands only in a key parameter: never in a file name, a type,
  # an input, a payload, options or another parameter; no message of any
  # refusal holds the key (expect_exit checks every failing case).
  printf 'kEyBytes-4f2a9c\n' >"$WORK/leak.key"
  local where
  for where in '"type": "${key}"' '"input": "${key}"' '"params": { "file": "leak_${key}.vtp" }' \
    '"params": { "payload": "${key}" }' '"options": "${key}"' '"params": { "merge_points": "${key}" }'; do
    cat >"$WORK/p.json" <<JSON
{ "stages": [ { "id": "r", "type": "read", "params": { "file": "$DATA/cow.off" } },
  { "id": "x", "type": "sanitize", $where },
  { "id": "w", "type": "write", "params": { "file": "$WORK/o.vtp" } } ] }
JSON
    expect_exit 2 $MM run "$WORK/p.json" --key-file "$WORK/leak.key"
    ! grep -q "kEyBytes" "$WORK/err" || fail "$where: the key is in the message"
  done
  ! ls "$WORK" | grep -q "kEyBytes" || fail "a file was named after the key"
  # A key file read as a mesh would have its first bytes quoted in the
  # parser's message: a key file is read as the key and as nothing else.
  cp "$WORK/leak.key" "$WORK/leak-key.ply"
  expect_exit 2 $MM embed --method cho-mean --key-file "$WORK/leak-key.ply" --message x \
    -i "$WORK/leak-key.ply" -o "$WORK/o.vtp"
  grep -q "read as the key and as nothing else" "$WORK/err" || fail "key as mesh: $(cat "$WORK/err")"
  expect_exit 2 $MM run "$SRC/../pipelines/embed.json" --key-file "$WORK/leak-key.ply" --set input="$WORK/leak-key.ply" \
    --set output="$WORK/o.vtp" --set method=cho-mean --set payload=00000000000000ff
  # A key parameter still takes it.
  cat >"$WORK/p.json" <<JSON
{ "stages": [ { "id": "r", "type": "read", "params": { "file": "$DATA/cow.off" } },
  { "id": "s", "type": "sanitize" },
  { "id": "e", "type": "cho-mean-embed", "params": { "key": "\${key}", "payload": "00000000000000ff" } },
  { "id": "w", "type": "write", "params": { "file": "$WORK/o.vtp" } } ] }
JSON
  expect_exit 0 $MM run "$WORK/p.json" --key-file "$WORK/leak.key"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/leak.key" -i "$WORK/o.vtp" --expect 00000000000000ff --json
  jq -e '.ber < 0.1 and .detected == true' "$WORK/out" >/dev/null || fail "the key parameter did not get the key: $(cat "$WORK/out")"
}

case_output_has_no_trace() {
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/cow.off" -o "$WORK/m.vtp" --inspect "$WORK/inspect.vtp"
  for word in BinId Displacement Watermark cho; do
    grep -q "$word" "$WORK/m.vtp" && fail "watermarked file mentions $word"
  done
  grep -q "BinId" "$WORK/inspect.vtp" || fail "inspection file lacks BinId"
  grep -q "DisplacementMagnitude" "$WORK/inspect.vtp" || fail "inspection file lacks DisplacementMagnitude"
  grep -q "cli test key" "$WORK/inspect.vtp" && fail "inspection file holds the key"
  true
}

case_deterministic_across_threads() {
  for t in 1 2; do
    expect_exit 0 $MM embed --method cho-var --threads $t --key-file "$WORK/key" \
      --payload 0123456789abcdef -i "$DATA/armadillo.off" -o "$WORK/t$t.vtp" --inspect "$WORK/i$t.vtp"
  done
  expect_exit 0 $MM embed --method cho-var --threads 2 --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/armadillo.off" -o "$WORK/again.vtp"
  cmp -s "$WORK/t1.vtp" "$WORK/t2.vtp" || fail "1 and 2 threads give different files"
  cmp -s "$WORK/t2.vtp" "$WORK/again.vtp" || fail "two runs give different files"
  cmp -s "$WORK/i1.vtp" "$WORK/i2.vtp" || fail "inspection files differ"
}

case_json_types_checked() {
  # A value of the wrong JSON type is a usage error naming it, not an
  # internal error: pipelines, bench configurations, records.
  printf '{"name": 5, "stages": [{"type": "read"}]}' >"$WORK/p1.json"
  expect_exit 2 $MM run "$WORK/p1.json"
  grep -q '"name" must be a string' "$WORK/err" || fail "$(cat "$WORK/err")"
  printf '{"stages": [{"id": [1], "type": "read"}]}' >"$WORK/p2.json"
  expect_exit 2 $MM run "$WORK/p2.json"
  printf '{ "name": 3, "mesh_dir": "%s", "meshes": ["cow.off"], "methods": ["cho-mean"], "attacks": [] }' "$DATA" >"$WORK/b1.json"
  expect_exit 2 $MM bench "$WORK/b1.json" --out "$WORK/b1" -q
  printf '{ "mesh_dir": "%s", "meshes": ["cow.off"], "methods": [{"method": "cho-mean", "area_weighted": "yes"}], "attacks": [] }' "$DATA" >"$WORK/b2.json"
  expect_exit 2 $MM bench "$WORK/b2.json" --out "$WORK/b2" -q
  grep -q "true or false" "$WORK/err" || fail "$(cat "$WORK/err")"
  expect_exit 0 $MM embed --method normal-bins --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/cow.off" -o "$WORK/nb.off" --record "$WORK/r.json" -q
  jq '.format = {"x": 1}' "$WORK/r.json" >"$WORK/r2.json"
  expect_exit 3 $MM extract --method normal-bins --key-file "$WORK/key" -i "$WORK/nb.off" --record "$WORK/r2.json"
  grep -q "not a normal-bins record" "$WORK/err" || fail "$(cat "$WORK/err")"
}

case_bounded_json() {
  # Pipelines, jobs and records nested too deep, or with too many stages:
  # refused with a message, never a crash.
  python3 -c 'print("{\"stages\": [{\"type\": \"read\", \"options\": " + "{\"a\": " * 150000 + "1" + "}" * 150000 + "}]}")' >"$WORK/deep.json"
  expect_exit 2 $MM run "$WORK/deep.json"
  grep -q "nested deeper" "$WORK/err" || fail "deep pipeline: $(cat "$WORK/err")"
  python3 -c '
import json
print(json.dumps({"stages": [{"id": "s%d" % i, "type": "sanitize"} for i in range(10000)]}))' >"$WORK/many.json"
  expect_exit 2 timeout 20 $MM run "$WORK/many.json"
  grep -q "at most 256" "$WORK/err" || fail "many stages: $(cat "$WORK/err")"
  evidence_job "$WORK/e" '["ann"]'
  python3 -c 'print("[" * 100000 + "]" * 100000)' >"$WORK/e/job.json"
  expect_exit 2 $MM batch "$WORK/e/job.json" -q
  cat >"$WORK/p.json" <<JSON
{ "stages": [ { "id": "r", "type": "read", "params": { "file": "$DATA/cow.off" } },
  { "id": "s", "type": "sanitize", "options": "\${options}" } ] }
JSON
  expect_exit 2 $MM run "$WORK/p.json" --set "options=$(python3 -c 'print("{\"a\": " + "[" * 100 + "]" * 100 + "}")')"
  grep -q "nested deeper" "$WORK/err" || fail "deep options: $(cat "$WORK/err")"
  # Records: a deep one (180 KB), a large one with a bad MAC.
  expect_exit 0 $MM embed --method normal-bins --record "$WORK/r.json" --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/n.vtp" -q
  python3 -c 'print("{\"format\": " + "[" * 90000 + "]" * 90000 + "}")' >"$WORK/deep-record.json"
  expect_exit 3 $MM extract --method normal-bins --record "$WORK/deep-record.json" --key-file "$WORK/key" -i "$WORK/n.vtp"
  python3 - "$WORK/r.json" "$WORK/big-record.json" "$WORK/big-old-record.json" <<'PY'
import sys
text = open(sys.argv[1]).read()
lead = ',\n "mac": "'
signed = text[:text.rindex(lead)]
pad = ' "padding": [' + ",".join(["0.125"] * 40000000) + '],\n'
open(sys.argv[2], "w").write("{\n" + pad + signed[2:] + lead + "0" * 64 + '"\n}\n')
# The same members in the earlier layout (the MAC not last): too large to
# parse before its MAC is checked.
open(sys.argv[3], "w").write("{\n" + pad + ' "mac": "' + "0" * 64 + '",\n' + signed[2:] + "\n}\n")
PY
  local t0 t1
  t0=$(date +%s%N)
  expect_exit 3 /usr/bin/env time -f '%M' -o "$WORK/rss" $MM extract --method normal-bins --record "$WORK/big-record.json" --key-file "$WORK/key" -i "$WORK/n.vtp"
  t1=$(date +%s%N)
  grep -q "does not authenticate" "$WORK/err" || fail "large record: $(cat "$WORK/err")"
  [ "$(tail -1 "$WORK/rss")" -lt 400000 ] || fail "a large record with a bad MAC took $(tail -1 "$WORK/rss") KB"
  echo "large record refused in $(( (t1 - t0) / 1000000 )) ms, $(tail -1 "$WORK/rss") KB" >&2
  expect_exit 3 /usr/bin/env time -f '%M' -o "$WORK/rss" $MM extract --method normal-bins --record "$WORK/big-old-record.json" --key-file "$WORK/key" -i "$WORK/n.vtp"
  grep -q "refused before parsing" "$WORK/err" || fail "large old record: $(cat "$WORK/err")"
  [ "$(tail -1 "$WORK/rss")" -lt 600000 ] || fail "a large old-layout record took $(tail -1 "$WORK/rss") KB"
  # Records of the earlier layout (MAC of the re-serialised members) stay
  # readable.
  python3 - "$WORK/r.json" <<'PY' || fail "the record's MAC is not its last member"
import json, sys
text = open(sys.argv[1]).read()
assert text.endswith('"\n}\n') and list(json.loads(text).keys())[-1] == "mac", text[-100:]
PY
}

case_method_descriptions() {
  # `meshmark methods --json` against what the filters do: without
  # --strength each method embeds at its described default (cho-var used
  # 0.02, cho-mean's), reports it, and writes the bytes that the default
  # given explicitly writes.
  expect_exit 0 $MM methods --json
  cp "$WORK/out" "$WORK/methods.json"
  # Each method once, the shipped ones among them (a new folder adds to them).
  jq -e '[.methods[].name] | (length == (unique | length)) and
    (["cho-mean", "cho-var", "geodesic-mean", "geodesic-var", "geodesic-robust",
      "geodesic-private", "normal-bins", "surface-private"] - . == [])' "$WORK/methods.json" \
    >/dev/null || fail "the methods: $(jq -c '[.methods[].name]' "$WORK/methods.json")"
  [ "$(jq -r '.schema_version' "$WORK/methods.json")" = 1 ] || fail "no schema_version"
  for m in cho-mean cho-var geodesic-mean geodesic-var geodesic-robust; do
    local def; def=$(jq -r ".methods[] | select(.name == \"$m\") | .strength.default" "$WORK/methods.json")
    expect_exit 0 $MM embed --method "$m" --key-file "$WORK/key" --payload 0123456789abcdef \
      -i "$DATA/cow.off" -o "$WORK/d.vtp" --json
    [ "$(json_field .strength)" = "$def" ] || fail "$m: embed reports $(json_field .strength), described $def"
    expect_exit 0 $MM embed --method "$m" --strength "$def" --key-file "$WORK/key" \
      --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/s.vtp"
    cmp -s "$WORK/d.vtp" "$WORK/s.vtp" || fail "$m: the default differs from --strength $def"
  done
  expect_exit 0 $MM embed --method cho-var --strength 0.02 --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/s2.vtp"
  expect_exit 0 $MM embed --method cho-var --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/d.vtp"
  cmp -s "$WORK/d.vtp" "$WORK/s2.vtp" && fail "cho-var without --strength still embeds at 0.02"
  # A strength that std::to_string rounded to 0.000000 reaches the filter.
  expect_exit 0 $MM embed --method cho-mean --strength 4e-7 --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/tiny.vtp" --json
  [ "$(json_field .strength)" = 4e-07 ] || fail "embed --json reports $(json_field .strength)"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/d.vtp"
  cmp -s "$WORK/d.vtp" "$WORK/tiny.vtp" && fail "--strength 4e-7 fell back to the default"
  # The range check is the description's: the command and a pipeline refuse alike.
  expect_exit 2 $MM embed --method cho-mean --strength 0 --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/z.vtp"
  grep -qF "(0, 0.49]" "$WORK/err" || fail "no domain given for --strength 0"
  for bad in nan inf -0.1; do
    expect_exit 2 $MM embed --method cho-mean --strength "$bad" --key-file "$WORK/key" \
      --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/z.vtp"
  done
  expect_exit 2 $MM embed --method cho-mean --target-mrms nan --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/z.vtp"
  [ ! -e "$WORK/z.vtp" ] || fail "a refused embedding wrote its output"
  cat >"$WORK/p.json" <<JSON
{ "stages": [
  { "id": "r", "type": "read", "params": { "file": "$DATA/cow.off" } },
  { "id": "e", "type": "geodesic-mean-embed",
    "params": { "key": "\${key}", "payload": "0123456789abcdef", "strength": 0.6 } },
  { "id": "w", "type": "write", "params": { "file": "$WORK/pp.vtp" } } ] }
JSON
  expect_exit 2 $MM run "$WORK/p.json" --key-file "$WORK/key"
  grep -qF "(0, 0.49]" "$WORK/err" || fail "pipeline strength 0.6 not refused with its domain"
  sed 's/"strength": 0.6/"bins": 20000/; s/geodesic-mean-embed/normal-bins-embed/' "$WORK/p.json" >"$WORK/p2.json"
  expect_exit 2 $MM run "$WORK/p2.json" --key-file "$WORK/key"
  grep -q "bins" "$WORK/err" || fail "pipeline bins 20000 not refused"
  [ ! -e "$WORK/pp.vtp" ] || fail "a refused pipeline wrote its output"
  # An option the chosen method does not take is refused, naming its options.
  expect_exit 2 $MM embed --method cho-mean --equal-area --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/z.vtp"
  grep -q -- "--area-weighted" "$WORK/err" || fail "the method's own options are not named"
  # Every stage described, with its ports and parameters.
  expect_exit 0 $MM stages --json
  jq -e '.stages[] | select(.type == "surface-distance") | .inputs | length == 2' "$WORK/out" >/dev/null ||
    fail "surface-distance is not a two-input stage"
  jq -e '[.stages[] | .params[] | select(.type == "secret") | has("default")] | any | not' "$WORK/out" >/dev/null ||
    fail "a secret parameter has a default"
}

case_pinned_outputs() {
  # One marked mesh per method and variant, on a fetched mesh with a fixed
  # key: their SHA-256 must stay what tests/pinned_outputs.txt records
  # (MESHMARK_PIN_UPDATE=1 rewrites the file instead, to review in a diff).
  local pins="$SRC/../tests/pinned_outputs.txt" new="$WORK/pins" bad=0
  printf 'pinned key' >"$WORK/pkey"
  grep '^#' "$pins" >"$new"
  while read -r label want opts; do
    case "$label" in '#'* | '') continue ;; esac
    local extra=()
    case "$opts" in *normal-bins* | *-private*) extra=(--record "$WORK/$label.json") ;; esac
    # shellcheck disable=SC2086
    expect_exit 0 $MM embed $opts "${extra[@]}" --key-file "$WORK/pkey" --message pin \
      -i "$DATA/cow.off" -o "$WORK/$label.vtp"
    local got; got=$(sha256sum "$WORK/$label.vtp" | cut -d' ' -f1)
    printf '%-23s %s  %s\n' "$label" "$got" "$opts" >>"$new"
    if [ "$got" != "$want" ]; then
      echo "pinned output changed: $label ($opts): $got, pinned $want" >&2
      bad=1
    fi
  done < <(grep -v '^#' "$pins")
  if [ "${MESHMARK_PIN_UPDATE:-}" = 1 ]; then cp "$new" "$pins"; return 0; fi
  [ "$bad" = 0 ] || fail "pinned outputs changed (see above)"
}

case_frozen_parameters() {
  # The robustness methods' defaults are their frozen parameter files'
  # (experiments/robustness-params.json: geodesic-robust and geodesic-private;
  # experiments/robustness-params-surface.json and -v2.json: surface-private's
  # record versions 1 and 2): a change to one needs a new freeze. Each
  # unseen set is fetched into a folder of its own, never the test meshes',
  # and no two sets share a mesh.
  expect_exit 0 $MM methods --json
  cp "$WORK/out" "$WORK/methods.json"
  local frozen names m
  local params=("$SRC/../experiments/robustness-params.json" "$SRC/../experiments/robustness-params-surface.json"
    "$SRC/../experiments/robustness-params-surface-v2.json")
  for frozen in "${params[@]}"; do
    names=$(jq -c '.methods | keys' "$frozen") || fail "$frozen is not JSON"
    jq -S --argjson names "$names" '[.methods[]? // .[] | select(.name as $n | $names | index($n))
      | {key: .name, value: {embed: ([.embed_parameters[] | select(.default != null and .name != "diagnostics")
      | {(.name): .default}] | add), extract: ([.extract_parameters[] | select(.default != null)
      | {(.name): .default}] | add)}}] | from_entries' "$WORK/methods.json" >"$WORK/now.json" || fail "methods --json"
    jq -S '.methods' "$frozen" >"$WORK/frozen.json"
    [ "$(jq 'keys | length' "$WORK/now.json")" = "$(jq 'keys | length' "$WORK/frozen.json")" ] ||
      fail "$frozen lists $(jq -c keys "$WORK/frozen.json"), methods has $(jq -c keys "$WORK/now.json")"
    diff "$WORK/frozen.json" "$WORK/now.json" >"$WORK/diff" || fail "defaults differ from $frozen: $(cat "$WORK/diff")"
    for m in $(jq -r '.unseen_set.meshes[]' "$frozen"); do
      [ ! -e "$DATA/$m" ] || fail "$m, of an unseen set, is among the test meshes"
      grep -q "^$m " "$SRC/../data/fetch.sh" || fail "$m is not in data/fetch.sh"
    done
  done
  [ "$(jq -c '.methods | keys' "$SRC/../experiments/robustness-params.json")" = '["geodesic-private","geodesic-robust"]' ] ||
    fail "the first freeze's methods changed"
  local shared
  shared=$(jq -r '.unseen_set.meshes[]' "${params[@]}" | sort | uniq -d)
  [ -z "$shared" ] || fail "the unseen sets share $shared"
  # Each set in a folder of its own.
  [ "$(jq -r '.unseen_set.folder' "${params[@]}" | sort -u | wc -l)" = 3 ] || fail "unseen sets share a folder"
}
