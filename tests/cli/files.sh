# SPDX-License-Identifier: GPL-3.0-or-later
# Input and output files, for every command: hostile and odd inputs, outputs complete
# or absent, never over an input, only regular files.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_output_is_not_input() {
  cp "$DATA/cow.off" "$WORK/cow.off"
  local before; before=$(sha256sum <"$WORK/cow.off")
  expect_exit 2 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$WORK/cow.off" -o "$WORK/cow.off"
  expect_exit 2 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$WORK/cow.off" -o "$WORK/../$(basename "$WORK")/cow.off"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$WORK/cow.off" -o "$WORK/cow-marked.off"
  [ "$before" = "$(sha256sum <"$WORK/cow.off")" ] || fail "the input file was modified"
}

case_outputs_complete_or_absent() {
  local E="$MM embed --key-file $WORK/key --message safe -q" C="--method cho-mean"
  # A file-size limit (SIGXFSZ ignored by meshmark) stands for a full disk:
  # exit 4, the previous file untouched, no temporary file left.
  for ext in vtp ply obj stl off vtk; do
    printf 'previous good file\n' >"$WORK/prev.$ext"
    ( ulimit -f 20; $E $C -i "$DATA/armadillo.off" -o "$WORK/prev.$ext" ) >"$WORK/out" 2>"$WORK/err"
    local rc=$?
    [ $rc = 4 ] || fail ".$ext: exit $rc on a full disk (want 4): $(cat "$WORK/err")"
    grep -q "file size limit" "$WORK/err" || fail ".$ext: message $(cat "$WORK/err")"
    [ "$(cat "$WORK/prev.$ext")" = "previous good file" ] || fail ".$ext: the previous file changed"
  done
  ls -A "$WORK" | grep -q mmtmp && fail "temporary file left after a full disk"
  # Outputs compared with inputs and with each other by identity.
  cp "$DATA/cow.off" "$WORK/v.off"
  ln -s v.off "$WORK/link.off"
  ln "$WORK/v.off" "$WORK/hard.off"
  expect_exit 2 $MM extract --method cho-mean --key-file "$WORK/key" -i "$WORK/v.off" --inspect "$WORK/v.off"
  expect_exit 2 $E $C -i "$WORK/v.off" -o "$WORK/m.vtp" --inspect "$WORK/./m.vtp"
  expect_exit 2 $E --method normal-bins -i "$WORK/v.off" -o "$WORK/r.vtp" --record "$WORK/./r.vtp"
  grep -q "name the same file" "$WORK/err" || fail "record = output: $(cat "$WORK/err")"
  expect_exit 2 $E $C -i "$WORK/v.off" -o "$WORK/link.off"
  expect_exit 2 $E $C -i "$WORK/v.off" -o "$WORK/hard.off"
  cp "$WORK/key" "$WORK/key.off"
  expect_exit 2 $MM embed $C --key-file "$WORK/key.off" --message safe -q -i "$WORK/v.off" -o "$WORK/key.off"
  grep -q "refusing to overwrite" "$WORK/err" || fail "output over the key file: $(cat "$WORK/err")"
  cmp -s "$WORK/key" "$WORK/key.off" || fail "the key file was overwritten"
  expect_exit 2 $MM run "$SRC/../pipelines/embed.json" --key-file "$WORK/key" --set input="$WORK/v.off" \
    --set output="$WORK/../$(basename "$WORK")/v.off" --set method=cho-mean --set payload=00000000000000ff
  grep -q "refusing to overwrite" "$WORK/err" || fail "run over its input: $(cat "$WORK/err")"
  cmp -s "$WORK/v.off" "$DATA/cow.off" || fail "an input was modified"
  # An owner's record that cannot be written is an output failure (4).
  expect_exit 4 $E --method normal-bins -i "$WORK/v.off" -o "$WORK/r.vtp" --record "$WORK/no/dir/r.json"
  [ ! -e "$WORK/r.vtp" ] || fail "a failed record left the marked copy"
  # A failed --inspect leaves no -o either.
  expect_exit 4 $E $C -i "$WORK/v.off" -o "$WORK/o.vtp" --inspect "$WORK/no/dir/i.vtp"
  [ ! -e "$WORK/o.vtp" ] || fail "a failed run left its other output"
  # A stale temporary file of a dead owner on this host is removed; that of
  # a live one stays.
  local host boot; host=$(hostname | tr -c 'A-Za-z0-9.\n' '_'); boot=$(tr -d -- '-\n' </proc/sys/kernel/random/boot_id | cut -c1-12)
  local dead=999999; while kill -0 $dead 2>/dev/null; do dead=$((dead - 1)); done
  : >"$WORK/.m.vtp.mmtmp-$host-$boot-$dead-0"
  : >"$WORK/.m.vtp.mmtmp-$host-$boot-$$-0"
  : >"$WORK/.m.vtp.mmtmp-$host-000000000000-$$-1"
  expect_exit 0 $E $C -i "$WORK/v.off" -o "$WORK/m.vtp"
  [ ! -e "$WORK/.m.vtp.mmtmp-$host-$boot-$dead-0" ] || fail "a dead owner's temporary file stayed"
  [ ! -e "$WORK/.m.vtp.mmtmp-$host-000000000000-$$-1" ] || fail "a temporary file from before boot stayed"
  [ -e "$WORK/.m.vtp.mmtmp-$host-$boot-$$-0" ] || fail "a live owner's temporary file was removed"
  rm -f "$WORK"/.m.vtp.mmtmp-*
  # SIGTERM, SIGINT and kill -9 at seeded random moments: the output is the
  # old file or the complete new one; signals leave no temporary file, and
  # the next run removes what kill -9 left.
  $E $C -i "$DATA/dragon_vrip_res3.ply.gz" -o "$WORK/ref.vtp" --inspect "$WORK/refi.vtk" 2>/dev/null || fail "reference run"
  RANDOM=20261215
  local sig
  for sig in TERM INT KILL TERM INT KILL KILL KILL; do
    printf 'old\n' >"$WORK/k.vtp"
    $E $C -i "$DATA/dragon_vrip_res3.ply.gz" -o "$WORK/k.vtp" --inspect "$WORK/ki.vtk" 2>/dev/null &
    local pid=$!
    # Signal meshmark, not the shell's child before its exec: that child
    # still runs this script's EXIT trap, which removed $WORK (a short
    # delay under load made k.vtp, and the whole folder, vanish).
    local exe
    exe=$(readlink -f "${MM%% *}")
    while kill -0 $pid 2>/dev/null && [ "$(readlink /proc/$pid/exe 2>/dev/null)" != "$exe" ]; do sleep 0.001; done
    local delay="$((RANDOM % 10))$((RANDOM % 10))"
    sleep "0.$delay"
    kill -$sig $pid 2>/dev/null
    wait $pid 2>/dev/null
    if ! cmp -s "$WORK/k.vtp" "$WORK/ref.vtp" && [ "$(cat "$WORK/k.vtp" 2>&1)" != old ]; then
      fail "after SIG$sig (at 0.$delay s) the output is neither the old file nor the complete new one: $(ls -la "$WORK")"
    fi
    if [ $sig != KILL ] && ls -A "$WORK" | grep -q mmtmp; then fail "SIG$sig left a temporary file"; fi
    $E $C -i "$DATA/dragon_vrip_res3.ply.gz" -o "$WORK/k.vtp" --inspect "$WORK/ki.vtk" 2>/dev/null || fail "rerun"
    ls -A "$WORK" | grep -q mmtmp && fail "a temporary file left by SIG$sig survived the next run"
    cmp -s "$WORK/k.vtp" "$WORK/ref.vtp" || fail "the rerun differs from the reference"
  done
  true
}

case_unwritable_output() {
  expect_exit 4 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/cow.off" -o "$WORK/no/such/dir/out.vtp"
  expect_exit 2 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$DATA/cow.off" -o "$WORK/out.unknown"
  ls -A "$WORK" | grep -q tmp && fail "temporary file left behind"
  true
}

case_hostile_array_names() {
  # Names come from the input. An OBJ's material names (XML specials, a
  # byte that is not UTF-8, a surrogate) are values of its MaterialNames
  # array, never array names (VTK's OBJ reader named texture coordinate
  # arrays after them): the .vtp and .vtk made of it read back with them.
  local o="$WORK/h.obj"
  {
    printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\nvt 0 0\nvt 1 0\nvt 0 1\n'
    printf 'usemtl a"<&\nf 1/1 2/2 3/3\nusemtl a>\x27\xe6\nf 1/1 2/2 4/3\n'
    printf 'usemtl b\nf 1/1 3/2 4/3\nusemtl c\xed\xa0\x80\xc3\xa9\nf 2/1 3/2 4/3\nf 2/1 3/2 5/3\n'
  } >"$o"
  local f
  for f in h.vtp h.vtk; do
    expect_exit 0 $MM attack -q reorder --seed 1 -i "$o" -o "$WORK/$f"
    expect_exit 0 $MM info -i "$WORK/$f" --json
  done
  grep -aq 'Name="MaterialIds"' "$WORK/h.vtp" || fail "no MaterialIds: $(grep -ao 'Name="[^"]*"' "$WORK/h.vtp" | head -5)"
  grep -aq 'Name="MaterialNames"' "$WORK/h.vtp" || fail "no MaterialNames"
  [ "$(grep -aoc 'Name="a' "$WORK/h.vtp")" = 0 ] || fail "a material names an array"
  # A VTP's escaped names read unescaped: array and component names alike.
  cat >"$WORK/c.vtp" <<'VTP'
<?xml version="1.0"?>
<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">
  <PolyData>
    <Piece NumberOfPoints="4" NumberOfPolys="4">
      <PointData>
        <DataArray type="Float32" Name="v&lt;1" NumberOfComponents="2" ComponentName0="a&quot;b" ComponentName1="c&amp;d" format="ascii">0 0 1 0 0 1 1 1</DataArray>
      </PointData>
      <Points>
        <DataArray type="Float32" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0 0 0 1</DataArray>
      </Points>
      <Polys>
        <DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 0 1 3 0 2 3 1 2 3</DataArray>
        <DataArray type="Int32" Name="offsets" format="ascii">3 6 9 12</DataArray>
      </Polys>
    </Piece>
  </PolyData>
</VTKFile>
VTP
  expect_exit 0 $MM attack -q reorder --seed 1 -i "$WORK/c.vtp" -o "$WORK/c2.vtp"
  expect_exit 0 $MM info -i "$WORK/c2.vtp" --json
  grep -aq 'Name="v_1" NumberOfComponents="2" ComponentName0="a_b" ComponentName1="c_d"' "$WORK/c2.vtp" ||
    fail "component names: $(grep -ao '<DataArray[^>]*Name="v[^>]*' "$WORK/c2.vtp")"
  true
}

case_file_names_not_utf_text() {
  # A file name is bytes: one that is not UTF-8 (a Latin-1 'e' acute) is
  # read and written, and the JSON names it with U+FFFD instead of failing
  # after the output was written. A batch job refuses such an input name
  # (its registry and reports are JSON): exit 2, nothing made.
  local in out
  in="$WORK/m$(printf '\xe9').off"
  out="$WORK/o$(printf '\xe9').vtp"
  cp "$DATA/cow.off" "$in"
  expect_exit 0 $MM info -i "$in" --json
  jq -e . "$WORK/out" >/dev/null || fail "info: not JSON"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef -i "$in" -o "$out" --json
  [ "$(jq -r .output "$WORK/out")" = "$WORK/o$(printf '\xef\xbf\xbd').vtp" ] || fail "output name: $(cat "$WORK/out")"
  [ -s "$out" ] || fail "no output"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/key" -i "$out" --expect 0123456789abcdef --json
  [ "$(jq -r .ber "$WORK/out")" = 0 ] || fail "extract: $(cat "$WORK/out")"
  mkdir -p "$WORK/job/cat"
  mv "$in" "$WORK/job/cat/"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean" }' >"$WORK/job/j.json"
  expect_exit 2 $MM batch "$WORK/job/j.json" -q
  grep -q "not UTF-8" "$WORK/err" || fail "batch: $(cat "$WORK/err")"
  [ ! -e "$WORK/job/out" ] || fail "a refused job made its output folder"
}

case_endless_files() {
  # A device that never ends (/dev/zero) given as a key, a record, a job or
  # a catalogue entry: refused with a message, never read until memory runs
  # out. A key from a pipe still works.
  expect_exit 3 $MM embed -q --method cho-mean --key-file /dev/zero --payload 0123456789abcdef \
    -i "$DATA/cow.off" -o "$WORK/o.vtp"
  grep -q "longer than" "$WORK/err" || fail "key: $(cat "$WORK/err")"
  expect_exit 0 $MM embed -q --method normal-bins --record "$WORK/r.json" --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/o.vtp"
  expect_exit 3 $MM extract -q --method normal-bins --record /dev/zero --key-file "$WORK/key" -i "$WORK/o.vtp"
  grep -q "longer than" "$WORK/err" || fail "record: $(cat "$WORK/err")"
  expect_exit 2 $MM batch /dev/zero -q
  grep -q "longer than" "$WORK/err" || fail "job: $(cat "$WORK/err")"
  mkdir -p "$WORK/job/cat"
  cp "$DATA/cow.off" "$WORK/job/cat/"
  ln -s /dev/zero "$WORK/job/cat/zero.off"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean" }' >"$WORK/job/j.json"
  expect_exit 2 $MM batch "$WORK/job/j.json" -q
  grep -q "zero.off is not a regular file" "$WORK/err" || fail "catalogue: $(cat "$WORK/err")"
  expect_exit 0 $MM embed -q --method cho-mean --key-file <(printf 'a key from a pipe') \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/p.vtp"
}

case_hostile_fan() {
  # A fan of 20,000 faces around one point makes every closest-point query
  # of the registration test most faces (it took 19 s at 10,000, 100 s at
  # 40,000): the private methods refuse it quickly instead.
  awk 'BEGIN { n = 20000; pi = atan2(0, -1); print "OFF"; print n + 1, n, 0; print "0 0 1"
    for (i = 0; i < n; i++) printf "%.9f %.9f 0\n", cos(2 * pi * i / n), sin(2 * pi * i / n)
    for (i = 0; i < n; i++) print 3, 0, 1 + i, 1 + (i + 1) % n }' >"$WORK/fan.off"
  expect_exit 0 $MM embed -q --method normal-bins --record "$WORK/nb.json" --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/nb.vtp"
  expect_exit 0 $MM embed -q --method geodesic-private --record "$WORK/gp.json" --key-file "$WORK/key" \
    --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/gp.vtp"
  local m
  for m in normal-bins:nb geodesic-private:gp; do
    expect_exit 3 timeout 60 $MM extract -q --method "${m%%:*}" --record "$WORK/${m##*:}.json" \
      --key-file "$WORK/key" -i "$WORK/fan.off"
    grep -q "defeats the closest-point search" "$WORK/err" || fail "${m%%:*}: $(cat "$WORK/err")"
  done
  # The marked copies themselves still read.
  expect_exit 0 $MM extract -q --method normal-bins --record "$WORK/nb.json" --key-file "$WORK/key" \
    -i "$WORK/nb.vtp" --expect 0123456789abcdef --json
  [ "$(jq -r .ber "$WORK/out")" = 0 ] || fail "the normal-bins copy: $(cat "$WORK/out")"
}

case_third_party_inputs() {
  # Another project's odd and broken files (assimp-testmodels: UTF-16,
  # exotic numbers, truncated binary PLY, out-of-range indices, point
  # clouds, a count meant to exhaust memory, ...), fetched by data/fetch.sh.
  # Every command exits 0 (and what it wrote reads back), 1 or 3 with a
  # message: never a crash, a hang or another code.
  local dir rc n=0 accepted=0 refused=0
  dir="$(dirname "$DATA")/third-party"
  [ -f "$dir/.complete" ] || fail "no third-party files in $dir (data/fetch.sh fetches them)"
  check() { # label, then the command
    local label=$1
    shift
    timeout 120 "$@" >"$WORK/out" 2>"$WORK/err"
    rc=$?
    case $rc in
      0) accepted=$((accepted + 1)) ;;
      1 | 3)
        refused=$((refused + 1))
        grep -q "^meshmark: error: ." "$WORK/err" || fail "$label: exit $rc without a message: $(head -c 300 "$WORK/err")"
        ;;
      *) fail "$label: exit $rc: $(head -c 300 "$WORK/err")" ;;
    esac
  }
  for f in "$dir"/*; do
    n=$((n + 1))
    local b
    b=$(basename "$f")
    check "info $b" $MM info -i "$f" --json
    for m in cho-mean geodesic-var normal-bins; do
      rm -f "$WORK/o.vtp" "$WORK/r.json"
      local rec=()
      [ $m = normal-bins ] && rec=(--record "$WORK/r.json")
      check "embed $m $b" $MM embed -q --method $m "${rec[@]}" --key-file "$WORK/key" \
        --payload 0123456789abcdef -i "$f" -o "$WORK/o.vtp"
      if [ $rc = 0 ]; then
        $MM info -q -i "$WORK/o.vtp" >/dev/null 2>&1 || fail "embed $m $b: exit 0 but its output does not read"
      else
        [ ! -e "$WORK/o.vtp" ] || fail "embed $m $b: exit $rc but an output was written"
      fi
    done
    check "attack $b" $MM attack -q noise:0.1 --seed 1 -i "$f" -o "$WORK/a.vtp"
    check "extract $b" $MM extract -q --method geodesic-var --key-file "$WORK/key" -i "$f"
  done
  # Not vacuous: the corpus is there, some files are meshes, most are not.
  echo "third-party: $n files, $accepted runs accepted, $refused refused" >&2
  [ $n -ge 55 ] || fail "only $n third-party files"
  [ $accepted -ge 20 ] || fail "only $accepted runs accepted"
  [ $refused -ge 100 ] || fail "only $refused runs refused"
  ls -A "$WORK" | grep -q mmtmp && fail "a temporary file was left"
  true
}

case_bad_inputs() {
  # Every file under data/bad/ has its expected message in expected.tsv.
  for f in "$SRC"/bad/*; do
    local name; name=$(basename "$f")
    [ "$name" = expected.tsv ] && continue
    local want; want=$(awk -F'\t' -v n="$name" '$1 == n { print $2 }' "$SRC/bad/expected.tsv")
    [ -n "$want" ] || fail "$name has no expected message in data/bad/expected.tsv"
    expect_exit 3 $MM info -i "$f"
    grep -qF -- "$want" "$WORK/err" || fail "$name: message '$(cat "$WORK/err")' lacks '$want'"
    expect_exit 3 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
      -i "$f" -o "$WORK/out.vtp"
    grep -q "$name" "$WORK/err" || fail "$name: message does not name the file: $(cat "$WORK/err")"
    [ ! -e "$WORK/out.vtp" ] || fail "$name: an output file was written"
    expect_exit 3 $MM info -i "$f" --json
    [ ! -s "$WORK/out" ] || fail "$name: info printed to stdout on error"
  done
  expect_exit 3 $MM info -i "$WORK/does-not-exist.off"
  grep -q "no such file" "$WORK/err" || fail "missing file message"
  expect_exit 3 $MM info -i "$WORK"
  expect_exit 3 $MM embed --method cho-mean --key-file "$WORK/nokey" --payload 0123456789abcdef \
    -i "$DATA/cow.off" -o "$WORK/out.vtp"
}

case_hostile_inputs() {
  # Made here rather than committed: a gzip bomb, deep XML, many vertices.
  head -c $((3 << 20)) /dev/zero | gzip -c >"$WORK/bomb.off.gz"
  expect_exit 3 $MM info -i "$WORK/bomb.off.gz" --max-gz-size 2
  grep -q "more than 2 MiB" "$WORK/err" || fail "gzip bomb message: $(cat "$WORK/err")"
  python3 -c "import sys; sys.stdout.write('<VTKFile>' + '<a>' * 200000)" >"$WORK/deep.vtp"
  expect_exit 3 $MM info -i "$WORK/deep.vtp"
  grep -q "nested more than" "$WORK/err" || fail "deep XML message: $(cat "$WORK/err")"
  expect_exit 3 $MM info -i "$DATA/cow.off" --max-vertices 1000
  grep -q "2904 vertices is over the limit of 1000" "$WORK/err" || fail "limit: $(cat "$WORK/err")"
  expect_exit 0 $MM info -i "$DATA/cow.off" --max-vertices 2904
  expect_exit 0 $MM info -i "$DATA/dragon_vrip_res3.ply.gz" --max-gz-size 64
  expect_exit 2 $MM info -i "$DATA/cow.off" --max-vertices 0
}

case_formats_round_trip() {
  for ext in vtp ply obj stl off vtk; do
    expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
      -i "$DATA/camel.off" -o "$WORK/m.$ext"
    expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/key" -i "$WORK/m.$ext" \
      --json --expect 0123456789abcdef
    [ "$(json_field .ber)" = 0 ] || fail "BER after writing and reading .$ext: $(json_field .ber)"
    [ "$(json_field .correlation)" = 1 ] || fail "correlation of identical bits is not 1"
  done
  expect_exit 0 $MM info -i "$DATA/teapot.js" --json
  [ "$(json_field .components)" = 32 ] || fail "teapot patches"
}

case_outputs_only_regular_files() {
  # An output that is a device or a FIFO is refused (never replaced), and
  # so is one that is the key file of a run; a long name still works.
  mkfifo "$WORK/fifo.vtp"
  local E="$MM embed --method cho-mean --key-file $WORK/key --message x -q -i $DATA/cow.off"
  expect_exit 2 $E -o "$WORK/fifo.vtp"
  [ -p "$WORK/fifo.vtp" ] || fail "the FIFO was replaced"
  ln -s /dev/null "$WORK/null.vtp"
  expect_exit 2 $E -o "$WORK/null.vtp"
  [ -c /dev/null ] || fail "/dev/null was replaced"
  grep -q "not a regular file" "$WORK/err" || fail "device: $(cat "$WORK/err")"
  expect_exit 2 $E -o "$WORK/m.vtp" --inspect "$WORK/fifo.vtp"
  expect_exit 2 $MM attack noise:0.1 -i "$DATA/cow.off" -o "$WORK/null.vtp" -q
  local long; long=$(printf 'l%.0s' $(seq 240)).vtp
  expect_exit 0 $E -o "$WORK/$long"
  [ -s "$WORK/$long" ] || fail "a 244-byte name was not written"
  # run: an output over the run's key file.
  cp "$WORK/key" "$WORK/key.off"
  cat >"$WORK/p.json" <<'JSON'
{ "stages": [ { "id": "r", "type": "read", "params": { "file": "${input}" } },
  { "id": "w", "type": "write", "params": { "file": "${out}" } } ] }
JSON
  expect_exit 2 $MM run "$WORK/p.json" --key-file "$WORK/key.off" --set input="$DATA/cow.off" --set out="$WORK/key.off"
  cmp -s "$WORK/key" "$WORK/key.off" || fail "run replaced the key file"
  # registry export over the key or the registry itself.
  evidence_job "$WORK/e" '["ann"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q
  local reg="$WORK/e/out/registry.sqlite" before kb
  before=$(sha "$reg"); kb=$(sha "$WORK/e/key.bin")
  expect_exit 2 $MM registry export --registry "$reg" --key-file "$WORK/e/key.bin" -o "$WORK/e/key.bin"
  expect_exit 2 $MM registry export --registry "$reg" --key-file "$WORK/e/key.bin" -o "$reg"
  expect_exit 2 $MM registry export --registry "$reg" --key-file "$WORK/e/key.bin" -o "$WORK/fifo.vtp"
  [ "$(sha "$reg")" = "$before" ] && [ "$(sha "$WORK/e/key.bin")" = "$kb" ] || fail "export overwrote an input"
  # render: caps no picture reaches.
  expect_exit 2 $MM render -i "$DATA/cow.off" -o "$WORK/big.png" --size 8192x8192 -q
  python3 -c 'import json; print(json.dumps({"soft": [0.5] * 2000000}))' >"$WORK/x.json"
  expect_exit 2 $MM render --extract-json "$WORK/x.json" -o "$WORK/x.png" -q
  [ ! -e "$WORK/x.png" ] && [ ! -e "$WORK/big.png" ] || fail "a refused render wrote"
}

case_gzip_outputs() {
  # A .off.gz or .ply.gz output is written gzip-compressed (and reads back
  # as the same mesh); a batch with "format": "same" keeps a compressed
  # model compressed; another compressed output is refused.
  gzip -c "$DATA/cow.off" >"$WORK/cow.off.gz"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$WORK/cow.off.gz" -o "$WORK/m.off.gz" -q
  [ "$(head -c 2 "$WORK/m.off.gz" | od -An -tx1 | tr -d ' ')" = 1f8b ] || fail "m.off.gz is not gzip"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    -i "$WORK/cow.off.gz" -o "$WORK/m.off" -q
  cmp -s <(gunzip -c "$WORK/m.off.gz") "$WORK/m.off" || fail "the .off.gz copy is not the .off copy compressed"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/key" -i "$WORK/m.off.gz" --json
  [ "$(json_field .payload)" = 0123456789abcdef ] || fail "the .off.gz copy does not read back"
  expect_exit 0 $MM attack reorder -i "$DATA/cow.off" -o "$WORK/r.ply.gz" -q
  expect_exit 0 $MM info -i "$WORK/r.ply.gz" --json
  expect_exit 2 $MM attack reorder -i "$DATA/cow.off" -o "$WORK/r.obj.gz"
  [ ! -e "$WORK/r.obj.gz" ] || fail "an .obj.gz was written"
  mkdir -p "$WORK/g/cat"
  cp "$WORK/cow.off.gz" "$WORK/g/cat/"
  cp "$DATA/camel.off" "$WORK/g/cat/"
  head -c 32 /dev/urandom >"$WORK/g/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean", "format": "same" }' >"$WORK/g/job.json"
  expect_exit 0 $MM batch "$WORK/g/job.json" -q
  [ -f "$WORK/g/out/cat/cow.off.gz/ann.off.gz" ] || fail "the copy of cow.off.gz: $(find "$WORK/g/out" -type f | sort)"
  [ -f "$WORK/g/out/cat/camel.off/ann.off" ] || fail "the copy of camel.off: $(find "$WORK/g/out" -type f | sort)"
  gunzip -t "$WORK/g/out/cat/cow.off.gz/ann.off.gz" || fail "the batch copy is not gzip"
}

case_ply_copies_keep_the_file() {
  # A PLY scan with colours, a custom property, comment and obj_info lines:
  # its copy (embed --keep-structure, and batch with "format": "same") is
  # the file's bytes with only the vertex positions changed, and reads back.
  python3 - "$DATA/cow.off" "$WORK/scan.ply" <<'PY' || fail "scan.ply"
import struct, sys
w = open(sys.argv[1]).read().split()
nv, nf = int(w[1]), int(w[2])
v = [tuple(float(x) for x in w[4 + 3 * i:7 + 3 * i]) for i in range(nv)]
p, f = 4 + 3 * nv, []
for _ in range(nf):
    k = int(w[p]); f.append([int(x) for x in w[p + 1:p + 1 + k]]); p += 1 + k
out = bytearray(("ply\nformat binary_little_endian 1.0\ncomment a scanner's\nobj_info take 42\n"
    f"element vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"
    f"element face {nf}\nproperty list uchar int vertex_indices\nend_header\n").encode())
for i, q in enumerate(v):
    out += struct.pack('<3f3Bf', *q, i % 256, 20, 30, 0.5 * i)
for t in f:
    out += struct.pack('<B3i', 3, *t)
open(sys.argv[2], 'wb').write(bytes(out))
PY
  cat >"$WORK/same.py" <<'PY'
import sys
a, b = open(sys.argv[1], 'rb').read(), open(sys.argv[2], 'rb').read()
h = a.index(b'end_header\n') + 11
nv, rec = 2904, 19
assert len(a) == len(b) and a[:h] == b[:h], "the header or the size differs"
assert a[h + nv * rec:] == b[h + nv * rec:], "the faces differ"
other = sum(a[h + i * rec + 12:h + (i + 1) * rec] != b[h + i * rec + 12:h + (i + 1) * rec] for i in range(nv))
moved = sum(a[h + i * rec:h + i * rec + 12] != b[h + i * rec:h + i * rec + 12] for i in range(nv))
assert other == 0 and moved > nv // 2, f"other bytes changed in {other} vertices, {moved} moved"
PY
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/key" --payload 0123456789abcdef \
    --keep-structure -i "$WORK/scan.ply" -o "$WORK/copy.ply" -q
  python3 "$WORK/same.py" "$WORK/scan.ply" "$WORK/copy.ply" || fail "embed --keep-structure"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/key" -i "$WORK/copy.ply" --json
  [ "$(json_field .payload)" = 0123456789abcdef ] || fail "the copy does not read back"
  mkdir -p "$WORK/p/cat"
  cp "$WORK/scan.ply" "$WORK/p/cat/"
  head -c 32 /dev/urandom >"$WORK/p/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean", "format": "same" }' >"$WORK/p/job.json"
  expect_exit 0 $MM batch "$WORK/p/job.json" -q
  python3 "$WORK/same.py" "$WORK/scan.ply" "$WORK/p/out/cat/scan.ply/ann.ply" || fail "batch copy"
  # A pipeline whose "like" is a link named .ply to a device: refused at
  # once, nothing written (it was read to the 2 GiB cap).
  ln -s /dev/zero "$WORK/dev.ply"
  printf '{ "name": "p", "stages": [ { "id": "r", "type": "read", "params": { "file": "%s" } }, { "id": "w", "type": "write", "input": "r", "params": { "file": "%s", "like": "%s" } } ] }' \
    "$WORK/scan.ply" "$WORK/w.ply" "$WORK/dev.ply" >"$WORK/like.json"
  expect_exit 4 timeout 20 $MM run "$WORK/like.json"
  grep -q "not a regular file" "$WORK/err" || fail "$(cat "$WORK/err")"
  [ ! -e "$WORK/w.ply" ] || fail "written although its like file is a device"
}
