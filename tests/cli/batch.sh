# SPDX-License-Identifier: GPL-3.0-or-later
# meshmark batch: embed and trace jobs, resumption, MPI, the copies' structure, the
# job file and its paths.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_batch_embed_trace() {
  make_catalogue
  cat >"$WORK/job/embed.json" <<'JSON'
{ "kind": "embed", "inputs": ["cat/*/*"], "out": "out", "key_file": "key.bin",
  "licensees": ["ann", "ben", "cat", "dan", "eve"], "method": "cho-mean" }
JSON
  expect_exit 0 $MM batch "$WORK/job/embed.json" --json --jobs 2
  jq -e . "$WORK/out" >/dev/null || fail "batch --json stdout is not pure JSON"
  [ "$(json_field .copies_made)" = 15 ] || fail "not 15 copies: $(cat "$WORK/out")"
  [ "$(json_field .codeword_min_distance)" = 32 ] || fail "codewords closer than N/2"
  grep -q "15/15 copies" "$WORK/err" || fail "no progress shown: $(head -c 300 "$WORK/err")"
  local reg="$WORK/job/out/registry.sqlite"
  for l in ann ben cat dan eve; do
    for m in a/cow.off/$l.off b/cow.ply/$l.ply a/camel.off/$l.off; do
      [ -s "$WORK/job/out/cat/$m" ] || fail "missing copy out/cat/$m (the naming rule)"
    done
  done
  for f in batch-report.json batch-report.csv batch-report.md; do
    [ -s "$WORK/job/out/$f" ] || fail "no $f"
  done
  [ "$(jq '.copies | map(select(.status == "issued")) | length' "$WORK/job/out/batch-report.json")" = 15 ] ||
    fail "the report does not list 15 issued copies"
  # The registry records each copy with the sha256 of the file written.
  expect_exit 0 $MM registry export --registry "$reg" --key-file "$WORK/job/key.bin"
  [ "$(jq '.copies | length' "$WORK/out")" = 15 ] || fail "registry: not 15 copies"
  local out sha
  out=$(jq -r '.copies[] | select(.model == "cat/b/cow.ply" and .licensee == "dan") | .output' "$WORK/out")
  sha=$(jq -r '.copies[] | select(.model == "cat/b/cow.ply" and .licensee == "dan") | .output_sha256' "$WORK/out")
  [ "$out" = cat/b/cow.ply/dan.ply ] || fail "output not registered relative to the registry: $out"
  [ "$(sha256sum "$WORK/job/out/$out" | cut -d' ' -f1)" = "$sha" ] || fail "registered sha256 is not the file's"
  local keyhex
  keyhex=$(od -An -tx1 "$WORK/job/key.bin" | tr -d ' \n')
  ! grep -qa "$keyhex" "$reg" || fail "the key's hex is in the registry"
  ! od -An -tx1 "$reg" | tr -d ' \n' | grep -q "$keyhex" || fail "the key's bytes are in the registry"
  ! grep -qaF "$(base64 -w0 "$WORK/job/key.bin")" "$reg" || fail "the key's base64 is in the registry"
  # Each copy, attacked, is traced to its licensee; the original to nobody.
  for l in ann cat eve; do
    $MM attack noise:0.05 -i "$WORK/job/out/cat/a/camel.off/$l.off" -o "$WORK/s.off" -q
    expect_exit 0 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$WORK/job/key.bin" --json
    [ "$(json_field .licensee)" = "$l" ] || fail "camel copy of $l traced to $(jq -r .licensee "$WORK/out")"
    [ "$(json_field .model)" = cat/a/camel.off ] || fail "model not identified"
    jq -e '.false_accusation < 1e-6 and (.scores | length) > 1' "$WORK/out" >/dev/null ||
      fail "false_accusation/scores: $(cat "$WORK/out")"
  done
  expect_exit 0 $MM trace -i "$WORK/job/cat/a/cow.off" --registry "$reg" --key-file "$WORK/job/key.bin" --json
  jq -e '.licensee == null and .false_accusation > 1e-6' "$WORK/out" >/dev/null ||
    fail "the unmarked original accuses someone: $(cat "$WORK/out")"
  # Two licensees average their copies (collusion): the trace, its reading
  # standardized with the model's reference readings, accuses one of the
  # two, never an innocent.
  expect_exit 0 $MM attack average --with "$WORK/job/out/cat/a/camel.off/ben.off" \
    -i "$WORK/job/out/cat/a/camel.off/dan.off" -o "$WORK/avg.off" -q
  expect_exit 0 $MM trace -i "$WORK/avg.off" --registry "$reg" --key-file "$WORK/job/key.bin" --json
  jq -e '.licensee == "ben" or .licensee == "dan"' "$WORK/out" >/dev/null ||
    fail "an average of ben's and dan's copies accuses $(jq -r .licensee "$WORK/out")"
  jq -e '.scores[0].thresholds == "references" and .false_accusation <= 1e-6' "$WORK/out" >/dev/null ||
    fail "the average is not read with the references: $(jq -c '.scores[0]' "$WORK/out")"
  jq -e '[.scores[0].licensee, .scores[1].licensee] | sort == ["ben", "dan"]' "$WORK/out" >/dev/null ||
    fail "the colluders do not score best: $(jq -c .scores "$WORK/out")"
  expect_exit 3 $MM attack average --with "$WORK/job/out/cat/a/cow.off/ben.off" \
    -i "$WORK/job/out/cat/a/camel.off/dan.off" -o "$WORK/avg2.off" -q
  grep -q "same vertices" "$WORK/err" || fail "averaging two models: $(cat "$WORK/err")"
  expect_exit 2 $MM attack average -i "$WORK/job/out/cat/a/camel.off/dan.off" -o "$WORK/avg2.off"
  # A trace job over the copies of one licensee and the originals.
  mkdir -p "$WORK/job/suspects"
  cp "$WORK/job/out/cat/a/cow.off/ben.off" "$WORK/job/suspects/s1.off"
  cp "$WORK/job/out/cat/b/cow.ply/ben.ply" "$WORK/job/suspects/s2.ply"
  cp "$WORK/job/cat/a/camel.off" "$WORK/job/suspects/s3.off"
  printf 'OFF\n3 1 0\n0 0 0\n' >"$WORK/job/suspects/s4.off" # truncated
  cat >"$WORK/job/trace.json" <<'JSON'
{ "kind": "trace", "inputs": ["suspects/*"], "out": "traced", "registry": "out/registry.sqlite",
  "key_file": "key.bin" }
JSON
  expect_exit 5 $MM batch "$WORK/job/trace.json" --json -q
  [ "$(json_field .accused)" = 2 ] || fail "trace job: not 2 accused: $(cat "$WORK/out")"
  [ "$(json_field .failed)" = 1 ] || fail "trace job: the truncated suspect is not a failure"
  jq -e '.suspects | map(select(.licensee == "ben")) | length == 2' "$WORK/job/traced/trace-report.json" \
    >/dev/null || fail "trace report does not accuse ben twice"
  grep -q "s4.off.*failed" "$WORK/job/traced/trace-report.md" || fail "trace report omits the failure"
  # --registry with another key is refused.
  head -c 32 /dev/urandom >"$WORK/other.key"
  expect_exit 3 $MM trace -i "$WORK/s.off" --registry "$reg" --key-file "$WORK/other.key"
  grep -q "another key" "$WORK/err" || fail "wrong key not named: $(cat "$WORK/err")"
}

case_batch_job_errors() {
  make_catalogue
  local j="$WORK/job/j.json"
  job() { # job LICENSEES-JSON [EXTRA-JSON]
    printf '{ "kind": "embed", "inputs": ["cat/a/*.off"], "out": "out", "key_file": "key.bin", "licensees": %s, "method": "cho-mean" %s }\n' "$1" "${2:-}" >"$j"
  }
  for bad in '["../x"]' '["a/b"]' '[".."]' '["x\u0001y"]' '[".hidden"]' '[""]' '["ann", "ANN"]' '[]'; do
    job "$bad"
    expect_exit 2 $MM batch "$j" -q
    grep -qi "licensee" "$WORK/err" || fail "licensee $bad: no reason: $(cat "$WORK/err")"
  done
  [ ! -e "$WORK/job/out" ] || fail "a refused job made its output folder"
  job '["ann"]' ', "options": { "strenght": 0.1 }'
  expect_exit 2 $MM batch "$j" -q
  grep -q "strenght" "$WORK/err" || fail "unknown option not named"
  job '["ann"]' ', "options": { "strength": 0 }'
  expect_exit 2 $MM batch "$j" -q
  job '["ann"]' ', "colour": 1'
  expect_exit 2 $MM batch "$j" -q
  printf '{ "kind": "embed", "inputs": ["cat/a/*.off"], "out": "cat", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean" }' >"$j"
  expect_exit 2 $MM batch "$j" -q
  grep -q "holds the input" "$WORK/err" || fail "an output tree over the catalogue is not refused"
  printf '{ "kind": "embed", "inputs": ["nothing/*.off"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean" }' >"$j"
  expect_exit 2 $MM batch "$j" -q
  job '["ann"]'
  sed -i 's/key.bin/missing.key/' "$j"
  expect_exit 3 $MM batch "$j" -q
  # 16 bits number 64 licensees ([16, 6, 6] extended BCH): 65 need more.
  job "$(jq -cn '[range(65) | "l\(.)"]')" ', "options": { "bits": 16 }'
  expect_exit 2 $MM batch "$j" -q
  grep -q "raise \"bits\"" "$WORK/err" || fail "too many licensees: $(cat "$WORK/err")"
  grep -q "at most 64 licensees" "$WORK/err" || fail "the limit is not named: $(cat "$WORK/err")"
  # A bad file in the catalogue: reported, the others done, exit 5.
  cp "$SRC/bad/truncated.ply" "$WORK/job/cat/a/broken.ply"
  printf '{ "kind": "embed", "inputs": ["cat/a/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann", "ben"], "method": "cho-mean" }' >"$j"
  expect_exit 5 $MM batch "$j" --json -q
  [ "$(json_field .copies_made)" = 4 ] || fail "the good models were not all marked"
  [ "$(json_field .copies_failed)" = 2 ] || fail "the bad model's copies are not reported failed"
  grep -q "broken.ply" "$WORK/err" || fail "the bad file is not named on stderr"
  jq -e '.copies | map(select(.status == "failed" and .error_kind == "input")) | length == 2' \
    "$WORK/job/out/batch-report.json" >/dev/null || fail "report: failures"
  ! ls "$WORK/job/out/cat/a/broken.ply" 2>/dev/null | grep -q . || fail "a failed model left copies"
  # A file name with a '|' keeps the markdown table one row per copy and
  # the CSV one record per copy (a line break is refused: a control
  # character).
  rm -rf "$WORK/job/out" "$WORK/job/cat/a/broken.ply"
  cp "$SRC/bad/truncated.ply" "$WORK/job/cat/a/x|y.ply"
  expect_exit 5 $MM batch "$j" -q
  local md="$WORK/job/out/batch-report.md"
  grep -q 'x\\|y.ply' "$md" || fail "markdown cell: $(grep -n 'ply' "$md")"
  [ "$(grep -c '^| ' "$md")" = "$(($(jq '.copies | length' "$WORK/job/out/batch-report.json") + 1))" ] ||
    fail "markdown rows: $(cat "$md")"
  python3 -c 'import csv,sys; r=list(csv.reader(open(sys.argv[1]))); assert len(r) == 7 and all(len(x) == 9 for x in r), r' \
    "$WORK/job/out/batch-report.csv" || fail "csv: $(cat "$WORK/job/out/batch-report.csv")"
}

case_batch_resume_after_kill() {
  # Killed (SIGKILL) at seeded random moments, then run again: only what is
  # missing is done, and the files and the registry's logical content end
  # up as after an uninterrupted run.
  mkdir -p "$WORK/job/cat"
  cp "$DATA/camel.off" "$DATA/man.off" "$DATA/fandisk.off" "$WORK/job/cat/"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  for out in ref run; do
    cat >"$WORK/job/$out.json" <<JSON
{ "kind": "embed", "inputs": ["cat/*.off"], "out": "$out", "key_file": "key.bin",
  "licensees": ["l1", "l2", "l3", "l4", "l5", "l6", "l7", "l8"], "method": "geodesic-var" }
JSON
  done
  local t0 total
  t0=$(date +%s%N)
  expect_exit 0 $MM batch "$WORK/job/ref.json" -q --jobs 2
  total=$(( ($(date +%s%N) - t0) / 1000000 )) # ms
  RANDOM=${MESHMARK_TEST_SEED:-7}
  local kills=0
  copies() { find "$WORK/job/run/cat" -type f -name 'l*.off' 2>/dev/null | wc -l; }
  for attempt in 1 2 3 4; do
    # Once the attempt has written a copy of its own (a worker sets up a
    # model, its reference readings and then its copies, so the first one
    # may take a while), then within 0-15 % of the uninterrupted time: each
    # attempt does some of what is left, and the later ones are still
    # killed.
    local at before
    at=$(awk -v t=$total -v r=$((RANDOM % 150)) 'BEGIN { printf "%.3f", t * r / 1e6 }')
    echo "kill ${at} s after a new copy (the whole job: ${total} ms)" >&2
    before=$(copies)
    $MM batch "$WORK/job/run.json" -q --jobs 2 >/dev/null 2>&1 &
    local pid=$!
    for _ in $(seq 1 500); do
      [ "$(copies)" -gt "$before" ] && break
      kill -0 $pid 2>/dev/null || break
      sleep 0.02
    done
    sleep "$at"
    kill -9 $pid 2>/dev/null && kills=$((kills + 1))
    wait $pid 2>/dev/null
    sleep 0.3 # the workers die with their parent (SIGTERM)
  done
  [ $kills -ge 2 ] || fail "the job ended before it could be killed ($kills kills)"
  expect_exit 0 $MM batch "$WORK/job/run.json" -q --jobs 2 --json
  [ "$(json_field '.copies_made + .copies_already_done')" = 24 ] || fail "resume: $(cat "$WORK/out")"
  [ "$(json_field .copies_already_done)" -gt 0 ] || fail "the resumed run redid everything"
  (cd "$WORK/job/ref" && find cat -type f | sort | xargs sha256sum) >"$WORK/ref.sums"
  (cd "$WORK/job/run" && find cat -type f | sort | xargs sha256sum) >"$WORK/run.sums"
  diff "$WORK/ref.sums" "$WORK/run.sums" >/dev/null || fail "outputs differ after the kills"
  [ "$(wc -l <"$WORK/ref.sums")" = 24 ] || fail "not 24 copies"
  ! find "$WORK/job/run" -name '.*mmtmp*' | grep -q . || fail "temporary files left behind"
  for d in ref run; do
    $MM registry export --registry "$WORK/job/$d/registry.sqlite" --key-file "$WORK/job/key.bin" |
      jq 'del(.copies[].created)' >"$WORK/$d.export"
  done
  diff "$WORK/ref.export" "$WORK/run.export" >/dev/null ||
    fail "registries differ: $(diff "$WORK/ref.export" "$WORK/run.export" | head -5)"
  # The same report but for the registry's head (its history: the
  # resumed run took more commits to reach the same content).
  cmp <(grep -v '^Registry head after the job' "$WORK/job/ref/batch-report.md") \
    <(sed 's/run\//ref\//g; s/run.json/ref.json/' "$WORK/job/run/batch-report.md" | grep -v '^Registry head after the job') >/dev/null ||
    fail "reports differ"
  grep -q '^Registry head after the job: [0-9]*:[0-9a-f]\{64\} ' "$WORK/job/run/batch-report.md" ||
    fail "the report does not give the registry's head"
}

case_batch_mpi() {
  # mpirun -np 2 and 3 on this machine: the same files and registry as one
  # process; rank 0 alone writes the registry and the reports.
  command -v mpirun >/dev/null || fail "mpirun is missing (scripts/setup.sh installs openmpi-bin)"
  mkdir -p "$WORK/job/cat"
  cp "$DATA/camel.off" "$DATA/fandisk.off" "$DATA/cow.off" "$WORK/job/cat/"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  local mpi=(mpirun --allow-run-as-root --oversubscribe)
  for run in one np2 np3; do
    cat >"$WORK/job/$run.json" <<JSON
{ "kind": "embed", "inputs": ["cat/*.off"], "out": "$run", "key_file": "key.bin",
  "licensees": ["l1", "l2", "l3", "l4", "l5"], "method": "geodesic-var" }
JSON
  done
  expect_exit 0 $MM batch "$WORK/job/one.json" -q --json
  [ "$(json_field .ranks)" = 1 ] || fail "a single process reports ranks"
  expect_exit 0 "${mpi[@]}" -np 2 $MM batch "$WORK/job/np2.json" -q --json
  [ "$(json_field .ranks)" = 2 ] || fail "np 2: $(cat "$WORK/out")"
  [ "$(json_field .copies_made)" = 15 ] || fail "np 2 made $(jq .copies_made "$WORK/out") copies"
  expect_exit 0 "${mpi[@]}" -np 3 $MM batch "$WORK/job/np3.json" -q --json
  [ "$(json_field .ranks)" = 3 ] || fail "np 3: $(cat "$WORK/out")"
  for run in one np2 np3; do
    (cd "$WORK/job/$run" && find cat -type f | sort | xargs sha256sum) >"$WORK/$run.sums"
    $MM registry export --registry "$WORK/job/$run/registry.sqlite" --key-file "$WORK/job/key.bin" |
      jq 'del(.copies[].created)' >"$WORK/$run.export"
  done
  [ "$(wc -l <"$WORK/one.sums")" = 15 ] || fail "not 15 copies"
  for run in np2 np3; do
    diff "$WORK/one.sums" "$WORK/$run.sums" >/dev/null || fail "$run: the copies differ"
    diff "$WORK/one.export" "$WORK/$run.export" >/dev/null || fail "$run: the registries differ"
  done
  # A trace job under mpirun, and a bad job that must not hang the ranks.
  mkdir -p "$WORK/job/sus"
  cp "$WORK/job/one/cat/camel.off/l4.off" "$WORK/job/sus/x.off"
  cp "$DATA/cow.off" "$WORK/job/sus/y.off"
  printf '{ "kind": "trace", "inputs": ["sus/*"], "out": "tr", "registry": "one/registry.sqlite", "key_file": "key.bin" }' >"$WORK/job/t.json"
  expect_exit 0 timeout 300 "${mpi[@]}" -np 2 $MM batch "$WORK/job/t.json" -q --json
  [ "$(json_field .accused)" = 1 ] || fail "trace under mpirun: $(cat "$WORK/out")"
  jq -e '.suspects[0].licensee == "l4" and .suspects[1].licensee == null' "$WORK/job/tr/trace-report.json" \
    >/dev/null || fail "trace under mpirun accused the wrong licensee"
  sed 's/"l1"/"a\/b"/' "$WORK/job/np2.json" >"$WORK/job/bad.json"
  timeout 120 "${mpi[@]}" -np 2 $MM batch "$WORK/job/bad.json" -q >/dev/null 2>&1
  local rc=$?
  [ $rc != 0 ] && [ $rc != 124 ] || fail "a bad job under mpirun: exit $rc (124: it hung)"
}

case_batch_private_method() {
  # normal-bins: each copy's owner's record beside it, registered; a trace
  # reads the suspect with the records of the nearest registered models,
  # also after the tree has moved with its registry.
  make_catalogue
  cat >"$WORK/job/nb.json" <<'JSON'
{ "kind": "embed", "inputs": ["cat/a/*.off"], "out": "out", "key_file": "key.bin",
  "licensees": ["ann", "ben", "cat"], "method": "normal-bins" }
JSON
  expect_exit 0 $MM batch "$WORK/job/nb.json" -q --json
  [ "$(json_field .copies_made)" = 6 ] || fail "normal-bins: not 6 copies"
  [ -s "$WORK/job/out/cat/a/camel.off/ben.record.json" ] || fail "no record beside the copy"
  expect_exit 0 $MM registry show ben --registry "$WORK/job/out/registry.sqlite" --key-file "$WORK/job/key.bin" --json
  jq -e '.copies | all(.record | endswith(".record.json"))' "$WORK/out" >/dev/null ||
    fail "records not registered: $(cat "$WORK/out")"
  mv "$WORK/job/out" "$WORK/moved"
  $MM attack noise:0.05 similarity -i "$WORK/moved/cat/a/camel.off/ben.off" -o "$WORK/s.off" -q
  expect_exit 0 $MM trace -i "$WORK/s.off" --registry "$WORK/moved/registry.sqlite" --key-file "$WORK/job/key.bin" --json
  [ "$(json_field .licensee)" = ben ] || fail "normal-bins copy traced to $(jq -r .licensee "$WORK/out"): $(cat "$WORK/out")"
  [ "$(json_field '.scores[0].model')" = cat/a/camel.off ] || fail "read with the wrong record"
  expect_exit 0 $MM trace -i "$WORK/job/cat/a/cow.off" --registry "$WORK/moved/registry.sqlite" --key-file "$WORK/job/key.bin" --json
  [ "$(jq -r .licensee "$WORK/out")" = null ] || fail "the unmarked original accuses someone"
}

case_batch_copies_keep_structure() {
  # A catalogue model with quads, texture coordinates and normals comes out
  # with its quads and the same texture coordinates, points moved, normals
  # recomputed; as OBJ and as PLY.
  mkdir -p "$WORK/job/cat"
  make_blob_obj "$WORK/job/cat/blob.obj"
  $MM attack reorder -i "$WORK/job/cat/blob.obj" -o "$WORK/job/cat/blob.ply" -q || fail "to PLY"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann", "ben"], "method": "cho-mean" }' >"$WORK/job/j.json"
  expect_exit 0 $MM batch "$WORK/job/j.json" -q --json
  [ "$(json_field .copies_made)" = 4 ] || fail "not 4 copies"
  local in="$WORK/job/cat/blob.obj" out="$WORK/job/out/cat/blob.obj/ben.obj"
  [ "$(grep -c '^f ' "$out")" = 4608 ] || fail "faces: $(grep -c '^f ' "$out")"
  [ "$(grep -Ec '^f [^ ]+ [^ ]+ [^ ]+ [^ ]+$' "$out")" = 4416 ] || fail "the quads did not stay quads"
  cmp <(grep '^vt' "$in" | awk '{ printf "%.6f %.6f\n", $2, $3 }') \
    <(grep '^vt' "$out" | awk '{ printf "%.6f %.6f\n", $2, $3 }') >/dev/null || fail "texture coordinates changed"
  local moved
  moved=$(paste -d' ' <(grep '^v ' "$in") <(grep '^v ' "$out") |
    awk '{ d = ($2-$6)^2 + ($3-$7)^2 + ($4-$8)^2; if (d > 1e-14) n++ } END { print n + 0 }')
  [ "$moved" -gt 1000 ] || fail "only $moved points moved"
  # Normals recomputed from the moved points: unit length, and not the input's.
  grep '^vn' "$out" | awk '{ l = sqrt($2^2 + $3^2 + $4^2); if (l < 0.999 || l > 1.001) bad++ } END { exit bad > 0 }' ||
    fail "normals are not unit vectors"
  ! cmp -s <(grep '^vn' "$in") <(grep '^vn' "$out") || fail "the normals were not recomputed"
  expect_exit 0 $MM info -i "$WORK/job/cat/blob.ply" --json
  local plyFaces
  plyFaces=$(json_field .as_read.faces)
  expect_exit 0 $MM info -i "$WORK/job/out/cat/blob.ply/ann.ply" --json
  [ "$(json_field .as_read.faces)" = "$plyFaces" ] || fail "PLY copy: faces"
  head -c 600 "$WORK/job/out/cat/blob.ply/ann.ply" | grep -aq "property float u" || fail "PLY copy lost its texture coordinates"
  expect_exit 0 $MM trace -i "$out" --registry "$WORK/job/out/registry.sqlite" --key-file "$WORK/job/key.bin" --json
  [ "$(json_field .licensee)" = ben ] || fail "the quad copy is not traced to ben: $(cat "$WORK/out")"
  # meshmark embed --keep-structure writes the same kind of copy (as it does
  # unasked for an OBJ written as OBJ); --sanitized the sanitized triangle
  # mesh. Both read back.
  local one="$WORK/one.obj" tri="$WORK/tri.obj"
  printf 'keep structure key' >"$WORK/job/key.bin"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$in" -o "$one" --keep-structure -q --json
  [ "$(json_field .keep_structure)" = true ] || fail "keep_structure not reported"
  [ "$(grep -Ec '^f [^ ]+ [^ ]+ [^ ]+ [^ ]+$' "$one")" = 4416 ] || fail "embed --keep-structure: the quads did not stay quads"
  cmp <(grep '^vt' "$in" | awk '{ printf "%.6f %.6f\n", $2, $3 }') \
    <(grep '^vt' "$one" | awk '{ printf "%.6f %.6f\n", $2, $3 }') >/dev/null || fail "embed --keep-structure: texture coordinates changed"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$in" -o "$WORK/unasked.obj" -q
  cmp -s "$one" "$WORK/unasked.obj" || fail "embed OBJ to OBJ does not keep the structure unasked"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$in" -o "$tri" --sanitized -q
  [ "$(grep -Ec '^f [^ ]+ [^ ]+ [^ ]+ [^ ]+$' "$tri")" = 0 ] || fail "embed --sanitized: the copy has quads"
  # The same marked points in both (Cho's own misses on this small blob, a
  # bit for some keys, are the same): the same bits read, and detected.
  local bitsOne
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/job/key.bin" -i "$one" --expect 0123456789abcdef --json -q
  bitsOne=$(json_field .bits)
  [ "$(json_field .detected)" = true ] || fail "embed --keep-structure: not detected: $(cat "$WORK/out")"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/job/key.bin" -i "$tri" --expect 0123456789abcdef --json -q
  [ "$(json_field .bits)" = "$bitsOne" ] || fail "the two copies read differently"
}

case_batch_surface_private() {
  # surface-private in a batch: each copy's record beside it and
  # registered; a copy cropped by 30 %, simplified by half and turned is
  # traced to its licensee through its record; an unmarked original of the
  # catalogue (man) accuses nobody.
  mkdir -p "$WORK/sj/cat"
  cp "$DATA/camel.off" "$DATA/man.off" "$WORK/sj/cat/"
  head -c 32 /dev/urandom >"$WORK/sj/key.bin"
  cat >"$WORK/sj/job.json" <<'JSON'
{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin",
  "licensees": ["ann", "ben"], "method": "surface-private" }
JSON
  expect_exit 0 $MM batch "$WORK/sj/job.json" -q --json
  [ "$(json_field .copies_made)" = 4 ] || fail "not 4 copies"
  [ -s "$WORK/sj/out/cat/camel.off/ben.record.json" ] || fail "no record beside the copy"
  expect_exit 0 $MM attack crop:30 simplify:50 similarity --seed 2 -i "$WORK/sj/out/cat/camel.off/ben.off" \
    -o "$WORK/sj/s.off" -q
  expect_exit 0 $MM trace -i "$WORK/sj/s.off" --registry "$WORK/sj/out/registry.sqlite" --key-file "$WORK/sj/key.bin" --json
  [ "$(json_field .licensee)" = ben ] || fail "traced to $(jq -r .licensee "$WORK/out"): $(cat "$WORK/out")"
  [ "$(json_field '.scores[0].model')" = cat/camel.off ] || fail "read with the wrong record"
  expect_exit 0 $MM trace -i "$WORK/sj/cat/man.off" --registry "$WORK/sj/out/registry.sqlite" --key-file "$WORK/sj/key.bin" --json
  [ "$(jq -r .licensee "$WORK/out")" = null ] || fail "the unmarked original accuses someone"
}

case_batch_files_distinct() {
  # "format" is an extension, not a path; the registry is none of the
  # job's reports, copies or records, nor its key or job file.
  evidence_job "$WORK/e" '["ann"]' ', "format": "/../../../../elsewhere/x.vtp"'
  expect_exit 2 $MM batch "$WORK/e/job.json" -q
  grep -q "format" "$WORK/err" || fail "format: $(cat "$WORK/err")"
  [ ! -e "$WORK/e/out" ] || fail "a refused job made its output folder"
  for f in "vtp/x" "." "v tp" "vtp\u0000" "x.vtp"; do
    evidence_job "$WORK/e" '["ann"]' ", \"format\": \"$f\""
    expect_exit 2 $MM batch "$WORK/e/job.json" -q
  done
  local r
  for r in out/batch-report.json out/batch-report.md out/cat/cow.off/ann.off key.bin job.json cat/cow.off; do
    evidence_job "$WORK/e" '["ann"]' ", \"registry\": \"$r\""
    local before; before=$(sha "$WORK/e/$r" 2>/dev/null || true)
    expect_exit 2 $MM batch "$WORK/e/job.json" -q
    grep -qi "registry" "$WORK/err" || fail "registry $r: $(cat "$WORK/err")"
    [ "$(sha "$WORK/e/$r" 2>/dev/null || true)" = "$before" ] || fail "registry $r: the file was written"
  done
  # The key file as a catalogue file (its bytes would be quoted).
  cp "$WORK/e/key.bin" "$WORK/e/cat/key.off"
  evidence_job "$WORK/e" '["ann"]'
  sed -i 's/"key.bin"/"cat\/key.off"/' "$WORK/e/job.json"
  expect_exit 2 $MM batch "$WORK/e/job.json" -q
  grep -q "read as the key and as nothing else" "$WORK/err" || fail "key as input: $(cat "$WORK/err")"
  rm "$WORK/e/cat/key.off"
  # A private method's record path.
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "surface-private", "registry": "out/cat/cow.off/ann.record.json" }' >"$WORK/e/job.json"
  expect_exit 2 $MM batch "$WORK/e/job.json" -q
  # "out" that goes up a folder is refused and creates nothing.
  mkdir -p "$WORK/e/models"
  evidence_job "$WORK/e" '["ann"]'
  sed -i 's/"out": "out"/"out": "models\/x\/.."/' "$WORK/e/job.json"
  expect_exit 2 $MM batch "$WORK/e/job.json" -q
  [ ! -e "$WORK/e/models/x" ] || fail "a refused job created models/x"
}

case_batch_inputs_contained() {
  # Catalogue entries whose real path leaves the job's folder (a linked
  # folder, a link to /etc/passwd) are refused on their real paths, and
  # nothing of them reaches a report or a message.
  mkdir -p "$WORK/outside" "$WORK/e/models"
  cp "$DATA/cow.off" "$WORK/outside/secret.off"
  evidence_job "$WORK/e" '["ann"]'
  ln -s "$WORK/outside" "$WORK/e/models/linkdir"
  ln -s /etc/passwd "$WORK/e/models/passwd.off"
  for pattern in "models/linkdir/*.off" "models/passwd.off" "models/*.off"; do
    sed -i "s|\"inputs\": \[[^]]*\]|\"inputs\": [\"$pattern\"]|" "$WORK/e/job.json"
    expect_exit 2 $MM batch "$WORK/e/job.json" -q
    grep -q "outside the folder" "$WORK/err" || fail "$pattern: $(cat "$WORK/err")"
    ! grep -q "root:" "$WORK/err" || fail "$pattern: /etc/passwd quoted"
    [ ! -e "$WORK/e/out" ] || fail "$pattern: the job made its output folder"
  done
  # The key file: only a regular file (a FIFO without a writer blocked).
  evidence_job "$WORK/e" '["ann"]'
  mkfifo "$WORK/e/fifo.key"
  sed -i 's/key.bin/fifo.key/' "$WORK/e/job.json"
  expect_exit 3 timeout 20 $MM batch "$WORK/e/job.json" -q
  grep -q "not a regular file" "$WORK/err" || fail "FIFO key: $(cat "$WORK/err")"
  # A link inside the output tree that leads out of it: refused.
  evidence_job "$WORK/e" '["ann"]'
  mkdir -p "$WORK/e/out"; ln -s "$WORK/outside" "$WORK/e/out/cat"
  expect_exit 5 $MM batch "$WORK/e/job.json" -q --json
  grep -q "outside the output folder" "$WORK/err" || fail "link out of the tree: $(cat "$WORK/err")"
  [ ! -e "$WORK/outside/cow.off" ] || fail "a folder was made outside the output tree"
  # A registered copy replaced by a link (to a device, or out of the tree):
  # not read for the resume check (no hang on /dev/zero), not counted as
  # done, and not written through (each copy fails, naming why).
  rm -rf "$WORK/e/out"
  evidence_job "$WORK/e" '["ann", "ben", "cat"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q
  rm "$WORK/e/out/cat/cow.off/ann.off" "$WORK/e/out/cat/cow.off/ben.off"
  ln -s /dev/zero "$WORK/e/out/cat/cow.off/ann.off"
  ln -s "$WORK/outside/secret.off" "$WORK/e/out/cat/cow.off/ben.off"
  expect_exit 5 timeout 60 $MM batch "$WORK/e/job.json" -q --json
  [ "$(json_field .copies_failed)" = 2 ] && [ "$(json_field .copies_already_done)" = 1 ] ||
    fail "linked copies: $(cat "$WORK/out")"
  grep -q "not a regular file" "$WORK/err" && grep -q "outside the output folder" "$WORK/err" ||
    fail "linked copies: $(cat "$WORK/err")"
  [ -c /dev/zero ] && cmp -s "$WORK/outside/secret.off" "$DATA/cow.off" || fail "a file behind a link was written"
}

case_licensee_names_unicode() {
  # Names a person reads as one are one (NFC, case folding); invisible,
  # format and control characters and white space at the ends refused.
  local bad
  for bad in '["café", "cafe\u0301"]' '["École", "école"]' '["acme", "ACME"]' '["acme "]' '[" acme"]' \
    '["acme\u00a0"]' '["ac\u200bme"]' '["a\u0085b"]' '["a\u2028b"]' '["ac\u00adme"]' '["\u3164acme"]' \
    '["a\ufeffb"]' '["a\ue000b"]'; do
    evidence_job "$WORK/e" "$bad"
    expect_exit 2 $MM batch "$WORK/e/job.json" -q
    grep -qi "licensee" "$WORK/err" || fail "$bad: $(cat "$WORK/err")"
  done
  [ ! -e "$WORK/e/out" ] || fail "a refused job made its output folder"
  evidence_job "$WORK/e" '["café", "Zoë Ltd", "東京"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q
  # A new name equal to a registered one under the rule: refused.
  evidence_job "$WORK/e" '["CAFÉ"]'
  expect_exit 2 $MM batch "$WORK/e/job.json" -q
  grep -q "registered already" "$WORK/err" || fail "colliding new name: $(cat "$WORK/err")"
  # A registry an older MeshMark wrote with names that collide today:
  # opens, names the collisions, and refuses another colliding name.
  sqlite3 "$WORK/v1.sqlite" <"$SRC/registry-v1.sql"
  sqlite3 "$WORK/v1.sqlite" "INSERT INTO licensees VALUES('café', 2); INSERT INTO licensees VALUES('cafe$(printf '\xcc\x81')', 3)"
  expect_exit 0 $MM registry upgrade "$WORK/v1.sqlite" --key-file "$WORK/e/key.bin"
  expect_exit 0 $MM registry list --registry "$WORK/v1.sqlite" --key-file "$WORK/e/key.bin"
  grep -q "are one name" "$WORK/err" || fail "collisions not named: $(cat "$WORK/err")"
}

case_batch_glob_skips_companions() {
  # A glob over a catalogue folder also matches an OBJ's .mtl and its
  # texture: they are left out (and said so), not a reason to refuse the
  # job; a companion named on its own is still refused.
  mkdir -p "$WORK/c/models"
  $MM attack reorder -i "$DATA/cow.off" -o "$WORK/c/models/cow.obj" -q || fail "cow.obj"
  printf 'newmtl skin\nKd 0.8 0.7 0.6\nmap_Kd skin.png\n' >"$WORK/c/models/cow.mtl"
  printf '\x89PNG\r\n' >"$WORK/c/models/skin.png"
  head -c 32 /dev/urandom >"$WORK/c/key.bin"
  printf '{ "kind": "embed", "inputs": ["models/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean" }' >"$WORK/c/job.json"
  expect_exit 0 $MM batch "$WORK/c/job.json" -q --json
  [ "$(json_field .copies_made)" = 1 ] || fail "copies: $(cat "$WORK/out")"
  jq -e '.not_models == ["models/cow.mtl", "models/skin.png"]' "$WORK/out" >/dev/null ||
    fail "not reported as not models: $(cat "$WORK/out")"
  grep -q "Not models" "$WORK/c/out/batch-report.md" || fail "the report does not list them"
  printf '{ "kind": "embed", "inputs": ["models/cow.mtl"], "out": "out2", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean" }' >"$WORK/c/job2.json"
  expect_exit 2 $MM batch "$WORK/c/job2.json" -q
  grep -q "not a mesh file" "$WORK/err" || fail "$(cat "$WORK/err")"
}

case_batch_many_licensees() {
  # Beyond the 64 Reed-Muller codewords of 64 bits: 300 licensees of one
  # model, extended BCH codewords ([64, 9, 28] for up to 512); the first 64 are
  # the codewords the Reed-Muller code gave them (a registry keeps its
  # codewords), and a noisy copy of licensee 250 is traced to it.
  mkdir -p "$WORK/job"
  cp "$DATA/cow.off" "$WORK/job/cow.off"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  jq -n '{ kind: "embed", inputs: ["cow.off"], out: "out", key_file: "key.bin",
    licensees: [range(300) | "l\(.)"], method: "cho-mean" }' >"$WORK/job/j.json"
  expect_exit 0 $MM batch "$WORK/job/j.json" --json -q
  [ "$(json_field .copies_made)" = 300 ] || fail "not 300 copies"
  jq -e '.codeword_min_distance == 28 and .licensee_code == "nested-ebch-1"' \
    "$WORK/job/out/batch-report.json" >/dev/null || fail "report: $(jq -c '{codeword_min_distance, licensee_code}' "$WORK/job/out/batch-report.json")"
  expect_exit 0 $MM attack -i "$WORK/job/out/cow.off/l250.off" -o "$WORK/s.ply" noise:0.05 similarity --seed 5 -q
  expect_exit 0 $MM trace -i "$WORK/s.ply" --registry "$WORK/job/out/registry.sqlite" \
    --key-file "$WORK/job/key.bin" --json -q
  [ "$(json_field .licensee)" = l250 ] || fail "not traced to l250: $(jq -c '{licensee, false_accusation, s: .scores[0:2]}' "$WORK/out")"
  jq -e '.hypotheses == 300 and .false_accusation <= 1e-6' "$WORK/out" >/dev/null ||
    fail "hypotheses or bound: $(jq -c '{hypotheses, false_accusation}' "$WORK/out")"
}

case_batch_calibration_shortfall() {
  # geodesic-var on the mushroom stops short of 0.05 % (at its calibration
  # ceiling, or lower where bits stay unreached, as the key falls): warned
  # once for the model (not once per copy), with the reason, and the report
  # carries the MRMS reached beside the target; so does `embed --json`.
  mkdir -p "$WORK/job"
  cp "$DATA/mushroom.off" "$WORK/job/mushroom.off"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  jq -n '{ kind: "embed", inputs: ["mushroom.off"], out: "out", key_file: "key.bin",
    licensees: ["ann", "ben", "cid"], method: "geodesic-var", target_mrms: 0.05 }' >"$WORK/job/j.json"
  expect_exit 0 $MM batch "$WORK/job/j.json" -q
  [ "$(grep -c "below the target 0.05 %" "$WORK/err")" = 1 ] || fail "not warned once: $(cat "$WORK/err")"
  grep -Eq "mushroom.off: MRMS 0.0[0-9]* % reached, below the target 0.05 %: the strength (stopped at the method's calibration ceiling 0.9|was lowered from 0.9 to)" "$WORK/err" ||
    fail "the warning does not say why: $(cat "$WORK/err")"
  jq -e '[.copies[] | .mrms_percent] | length == 3 and all(. < 0.97 * 0.05 and . > 0)' \
    "$WORK/job/out/batch-report.json" >/dev/null || fail "report: $(jq -c '.copies' "$WORK/job/out/batch-report.json")"
  grep -q "MRMS % (target 0.05)" "$WORK/job/out/batch-report.md" || fail "markdown report: no MRMS column"
  expect_exit 0 $MM embed --method geodesic-var --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$DATA/mushroom.off" -o "$WORK/m.vtp" --target-mrms 0.05 --json -q
  jq -e '.mrms_percent < 0.0485 and (.calibration_shortfall | test("below the target 0.05 %: "))' "$WORK/out" >/dev/null ||
    fail "embed --json: $(jq -c '{mrms_percent, calibration_shortfall}' "$WORK/out")"
  grep -q "warning: MRMS" "$WORK/err" || fail "embed: no warning"
}

case_trace_candidates_checked() {
  # The number of candidate models a trace may read: a whole number >= 1,
  # on the command line and in a trace job.
  mkdir -p "$WORK/job"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  cp "$DATA/cow.off" "$WORK/job/s.off"
  local c
  for c in 0 2.5 '"8"' -1; do
    printf '{ "kind": "trace", "inputs": ["s.off"], "out": "t", "registry": "r.sqlite", "key_file": "key.bin", "candidates": %s }' "$c" >"$WORK/job/j.json"
    expect_exit 2 $MM batch "$WORK/job/j.json" -q
    grep -q '"candidates"' "$WORK/err" || fail "candidates $c: $(cat "$WORK/err")"
  done
  expect_exit 2 $MM trace -i "$WORK/job/s.off" --registry "$WORK/job/r.sqlite" --key-file "$WORK/job/key.bin" --candidates 0
  ! [ -e "$WORK/job/t" ] || fail "a refused job wrote its folder"
}

# A catalogue of armadillo, camel and cow marked with surface-private for
# ann and ben under key text $1, in $WORK/job (registry in out/).
embed_three_private() {
  mkdir -p "$WORK/job/cat"
  cp "$DATA/armadillo.off" "$DATA/camel.off" "$DATA/cow.off" "$WORK/job/cat/"
  printf '%s' "$1" >"$WORK/job/key.bin"
  cat >"$WORK/job/embed.json" <<'JSON'
{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin",
  "licensees": ["ann", "ben"], "method": "surface-private", "target_mrms": 0.02 }
JSON
  expect_exit 0 $MM batch "$WORK/job/embed.json" -q
}

case_trace_ranked_catalogue() {
  # More models than a trace reads: 3 real ones and 30 decoys (real models
  # stretched, with records: perf/synthetic_registry.cpp --records). The
  # candidates are ranked by registration; a cropped copy (its own pose)
  # and a noised, moved one are traced to their licensee, the report
  # naming the real model and the models ranked.
  local syn
  syn="$(dirname "$MM")/synthetic_registry"
  if ! [ -x "$syn" ]; then
    echo "synthetic_registry not built (MESHMARK_BUILD_BENCHMARKS=OFF): case not run"
    return 0
  fi
  embed_three_private 'ranked trace test key'
  expect_exit 0 "$syn" "$WORK/job/out/registry.sqlite" "$WORK/job/key.bin" 30 2 --records "$WORK/job"
  expect_exit 0 $MM attack crop:30 --seed 3 -i "$WORK/job/out/cat/armadillo.off/ben.off" -o "$WORK/crop.ply" -q
  expect_exit 0 $MM attack noise:0.1 similarity --seed 5 -i "$WORK/job/out/cat/camel.off/ann.off" -o "$WORK/noise.ply" -q
  expect_exit 0 $MM trace -i "$WORK/crop.ply" --registry "$WORK/job/out/registry.sqlite" \
    --key-file "$WORK/job/key.bin" --json -q
  jq -e '.licensee == "ben" and .model == "cat/armadillo.off" and .ranked_by_registration > 8' "$WORK/out" >/dev/null ||
    fail "cropped copy: $(jq -c '{licensee, model, hypotheses, ranked_by_registration, skipped}' "$WORK/out")"
  expect_exit 0 $MM trace -i "$WORK/noise.ply" --registry "$WORK/job/out/registry.sqlite" \
    --key-file "$WORK/job/key.bin" --json -q
  jq -e '.licensee == "ann" and .model == "cat/camel.off" and .ranked_by_registration > 8' "$WORK/out" >/dev/null ||
    fail "noised, moved copy: $(jq -c '{licensee, model, hypotheses, ranked_by_registration, skipped}' "$WORK/out")"
}

case_trace_cropped_private() {
  # A cropped copy's shape summary moves away from its model's: the trace
  # reads the nearest models' records in turn (up to --candidates), names
  # the model whose record accused, and counts every planned candidate's
  # licensees as hypotheses.
  embed_three_private 'crop trace test key'
  expect_exit 0 $MM attack crop:30 --seed 3 -i "$WORK/job/out/cat/armadillo.off/ben.off" -o "$WORK/s.ply" -q
  expect_exit 0 $MM trace -i "$WORK/s.ply" --registry "$WORK/job/out/registry.sqlite" \
    --key-file "$WORK/job/key.bin" --json -q
  jq -e '.licensee == "ben" and .model == "cat/armadillo.off" and .hypotheses == 6' "$WORK/out" >/dev/null ||
    fail "cropped copy: $(jq -c '{licensee, model, hypotheses, model_distance, skipped}' "$WORK/out")"
  # One candidate of three: the models ranked by how well the copy
  # registers onto their records, the best one's record read alone (2
  # hypotheses), and it is the armadillo's.
  expect_exit 0 $MM trace -i "$WORK/s.ply" --registry "$WORK/job/out/registry.sqlite" \
    --key-file "$WORK/job/key.bin" --json -q --candidates 1
  jq -e '.licensee == "ben" and .model == "cat/armadillo.off" and .hypotheses == 2 and .ranked_by_registration == 3' "$WORK/out" >/dev/null ||
    fail "--candidates 1: $(jq -c '{licensee, model, hypotheses, ranked_by_registration}' "$WORK/out")"
}
