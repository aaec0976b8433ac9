#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Tests of the meshmark command as a user runs it. One case per call:
#   cli_tests.sh CASE        (CTest registers every case; --list lists them)
# Needs MESHMARK (the binary), MESHMARK_DATA (fetched meshes) and
# MESHMARK_SOURCE_DATA (data/ of the source tree).
set -uo pipefail

if [ "${1:-}" = "--list" ]; then
  grep -o '^case_[a-z0-9_]*' "${BASH_SOURCE[0]}" | sed 's/^case_//'
  exit 0
fi

MM=${MESHMARK:?MESHMARK not set}
DATA=${MESHMARK_DATA:?MESHMARK_DATA not set}
SRC=${MESHMARK_SOURCE_DATA:?MESHMARK_SOURCE_DATA not set}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
printf 'cli test key\n' >"$WORK/key"
unset MESHMARK_KEY

fail() { echo "FAIL: $*" >&2; exit 1; }
# no_key_in_messages: the messages of a failing command (stderr, and
# stdout) hold no key the case uses (every small file under $WORK named
# like a key), as raw bytes, hex or base64, with or without the trailing
# newline the key file reader strips.
hexof() { od -An -v -tx1 | tr -d ' \n'; }
declare -A KEY_FORMS # key file and its size and time -> its forms in hex
no_key_in_messages() {
  local keys k text n size form id
  keys=$(find "$WORK" -maxdepth 3 -type f -name '*key*' -size -4k ! -name '*.json' ! -name '*.sqlite' \
    ! -name '*.off' ! -name '*.vtp' ! -name '*.ply' ! -name '*.obj' 2>/dev/null)
  [ -n "$keys" ] || return 0
  text=$(cat "$WORK/err" "$WORK/out" 2>/dev/null | hexof)
  [ -n "$text" ] || return 0
  for k in $keys; do
    id="$k:$(stat -c %s:%Y "$k")"
    if [ -z "${KEY_FORMS[$id]:-}" ]; then
      size=$(stat -c %s "$k")
      KEY_FORMS[$id]=""
      # The key's bytes, and without the "\n" or "\r\n" the reader strips:
      # raw, as hex text, as base64.
      for n in "$size" $((size - 1)) $((size - 2)); do
        [ "$n" -ge 6 ] || continue
        KEY_FORMS[$id]+=" $(head -c "$n" "$k" | hexof) $(head -c "$n" "$k" | hexof | hexof)"
        KEY_FORMS[$id]+=" $(head -c "$n" "$k" | base64 -w0 | tr -d '=' | hexof)"
      done
    fi
    for form in ${KEY_FORMS[$id]}; do
      [[ $text != *"$form"* ]] || fail "a message holds a key's bytes ($k): $*; stderr: $(head -c 300 "$WORK/err")"
    done
  done
}
# expect_exit CODE cmd...: runs cmd, checks its exit code; output in $WORK/out, $WORK/err
# (a failing command's messages are checked for key bytes)
expect_exit() {
  local want=$1; shift
  "$@" >"$WORK/out" 2>"$WORK/err"
  local got=$?
  [ "$got" = "$want" ] || fail "exit $got (want $want): $*; stderr: $(head -c 600 "$WORK/err")"
  [ "$want" = 0 ] || no_key_in_messages "$@"
}
json_field() {
  local v
  v=$(jq -r "$1" "$WORK/out") || fail "stdout is not JSON: $(head -c 400 "$WORK/out")"
  [ "$v" != null ] || fail "no $1 in: $(head -c 400 "$WORK/out")"
  printf '%s\n' "$v"
}

case_help() {
  for sub in "" embed extract info run attack compare; do
    expect_exit 0 $MM $sub --help
    grep -q "Usage" "$WORK/out" || fail "no usage text for '$sub --help'"
  done
  expect_exit 2 $MM
  expect_exit 2 $MM embed --bogus-option
  expect_exit 2 $MM frobnicate
}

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

case_key_on_command_line_warns() {
  expect_exit 0 $MM embed --method cho-mean --key visible --payload 00000000000000ff \
    -i "$DATA/cow.off" -o "$WORK/m.vtp"
  grep -qi "visible to other users" "$WORK/err" || fail "no warning for --key"
  # The key file's trailing newline is stripped: the same key as --key.
  printf 'visible\n' >"$WORK/k2"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/k2" -i "$WORK/m.vtp" --json
  [ "$(json_field .payload)" = 00000000000000ff ] || fail "key file and --key differ"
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
  # Array names come from the input (an OBJ's materials name its texture
  # coordinate arrays): XML specials and a byte that is not UTF-8 must not
  # make a .vtp that no parser reads (VTK writes names as they are). Two
  # names equal once made safe stay distinct.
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
  grep -aq 'Name="a___"' "$WORK/h.vtp" || fail "names: $(grep -ao 'Name="[^"]*"' "$WORK/h.vtp" | head -5)"
  grep -aq 'Name="a____2"' "$WORK/h.vtp" || fail "the second name is not kept apart"
  grep -aq 'Name="b"' "$WORK/h.vtp" || fail "a safe name was changed"
  grep -aq "Name=\"c___$(printf '\xc3\xa9')\"" "$WORK/h.vtp" || fail "a surrogate is kept, or valid UTF-8 is not"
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

case_attack_list() {
  expect_exit 0 $MM attack --list --json
  jq -e 'map(.name) | index("noise") != null' "$WORK/out" >/dev/null || fail "noise not listed"
  expect_exit 2 $MM attack nosuch:3 -i "$DATA/cow.off" -o "$WORK/a.vtp"
  expect_exit 2 $MM attack noise -i "$DATA/cow.off" -o "$WORK/a.vtp"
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

case_bench_quick() {
  local cfg="$SRC/../bench/quick.json"
  expect_exit 0 $MM bench "$cfg" --out "$WORK/b" --json
  [ "$(json_field .computed)" = 12 ] || fail "quick bench did not compute its 12 cells"
  for f in report.md results.json results.csv; do [ -s "$WORK/b/$f" ] || fail "no $f"; done
  ls "$WORK"/b/plots/*.png >/dev/null 2>&1 || fail "no plot written"
  local r="$WORK/b/results.json"
  [ "$(jq '.summary | length' "$r")" = 12 ] || fail "summary rows"
  # Every trial reached its operating point (MRMS or MSDM2 at most the budget).
  jq -e '[.cells[] | select(.error == null) | select((.operating_point == "geometric" and .mrms_percent > 0.02) or (.operating_point == "perceptual" and .msdm2 > 0.2))] | length == 0' "$r" >/dev/null ||
    fail "a cell exceeds its distortion budget"
  jq -e '[.cells[] | select(.error != null)] | length == 0' "$r" >/dev/null || fail "failed cells in the quick bench"
  # Similarity and reordering do not change what is read.
  jq -e '[.cells[] | (.attacks | map({(.attack): .ber}) | add) | select(.similarity != .none or .reorder != .none)] | length == 0' "$r" >/dev/null ||
    fail "similarity or reordering changed the extracted bits"
  jq -e '[.cells[] | .attacks[] | select(.attack == "none") | .ber] | add / length < 0.05' "$r" >/dev/null ||
    fail "clean BER too high"
  grep -q "| noise 0.1 / 0.3 |" "$WORK/b/report.md" || fail "report lacks the noise row"
  # Resumable: a second run computes nothing and writes the same tables.
  cp "$WORK/b/results.csv" "$WORK/first.csv"
  expect_exit 0 $MM bench "$cfg" --out "$WORK/b" --json
  [ "$(json_field .computed)" = 0 ] || fail "resume recomputed cells"
  cmp -s "$WORK/first.csv" "$WORK/b/results.csv" || fail "resumed run changed the results"
  # Reproducible whatever the job count.
  expect_exit 0 $MM bench "$cfg" --out "$WORK/b1" --jobs 1 -q
  cmp -s "$WORK/first.csv" "$WORK/b1/results.csv" || fail "1 job and the default give different numbers"
  # --rebuild-cell: the embedding a cell measured, written out (the same
  # strength and distortion as its cell file).
  local cell=cho-mean__elephant_off__perceptual__t0
  expect_exit 0 $MM bench "$cfg" --rebuild-cell $cell --marked-out "$WORK/cell.vtp" --json
  [ -s "$WORK/cell.vtp" ] || fail "no marked mesh written"
  for f in strength mrms_percent msdm2 hausdorff_percent; do
    [ "$(json_field .$f)" = "$(jq .$f "$WORK/b1/cells/$cell.json")" ] || fail "rebuilt $f differs"
  done
  expect_exit 2 $MM bench "$cfg" --rebuild-cell no-such-cell --marked-out "$WORK/x.vtp"
  expect_exit 2 $MM bench "$cfg" -q
  # --report-only: the reports of the cells done, computing none; a partial
  # one says how many of the configuration's cells it holds.
  ls "$WORK"/b1/cells/*.json | head -n 5 | xargs rm -f
  expect_exit 0 $MM bench "$cfg" --out "$WORK/b1" --report-only --json
  [ "$(json_field .computed)" = 0 ] || fail "--report-only computed cells"
  [ "$(json_field .cells_reported)" = 7 ] || fail "--report-only reported $(json_field .cells_reported) cells"
  grep -q "Partial report: 7 of 12 cells done" "$WORK/b1/report.md" || fail "the partial report does not say so"
  jq -e '.partial == true and .cells_in_config == 12 and (.cells | length) == 7' "$WORK/b1/results.json" >/dev/null ||
    fail "results.json does not say it is partial"
  rm -f "$WORK"/b1/cells/*.json
  expect_exit 1 $MM bench "$cfg" --out "$WORK/b1" --report-only
  grep -q "no cell is done yet" "$WORK/err" || fail "$(cat "$WORK/err")"
}

case_attacks_all() {
  for a in noise:0.3 gnoise:0.1 smooth:5 sinc:10 quantize:8 simplify:50 simplify-lt:30 cluster:15 \
    subdivide:midpoint subdivide:loop subdivide:sqrt3 remesh:2 crop:30 similarity reorder; do
    expect_exit 0 $MM attack "$a" --seed 2 -i "$DATA/cow.off" -o "$WORK/a.ply"
    expect_exit 0 $MM info -i "$WORK/a.ply" --json
    [ "$(json_field .faces)" -gt 0 ] || fail "$a left no faces"
  done
  # Attacks apply in order; the same seed gives the same file.
  expect_exit 0 $MM attack noise:0.1 similarity --seed 5 -i "$DATA/cow.off" -o "$WORK/x1.vtp"
  expect_exit 0 $MM attack noise:0.1 similarity --seed 5 -i "$DATA/cow.off" -o "$WORK/x2.vtp"
  cmp -s "$WORK/x1.vtp" "$WORK/x2.vtp" || fail "attack not reproducible"
}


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

case_geodesic_deterministic() {
  for t in 1 2; do
    expect_exit 0 $MM embed --method geodesic-var --threads $t --key-file "$WORK/key" \
      --payload 0123456789abcdef -i "$DATA/cow.off" -o "$WORK/t$t.vtp"
  done
  cmp -s "$WORK/t1.vtp" "$WORK/t2.vtp" || fail "1 and 2 threads give different files"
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

case_frozen_parameters() {
  # The robustness methods' defaults are their frozen parameter files'
  # (bench/robustness-params.json: geodesic-robust and geodesic-private;
  # bench/robustness-params-surface.json and -v2.json: surface-private's
  # record versions 1 and 2): a change to one needs a new freeze. Each
  # unseen set is fetched into a folder of its own, never the test meshes',
  # and no two sets share a mesh.
  expect_exit 0 $MM methods --json
  cp "$WORK/out" "$WORK/methods.json"
  local frozen names m
  local params=("$SRC/../bench/robustness-params.json" "$SRC/../bench/robustness-params-surface.json"
    "$SRC/../bench/robustness-params-surface-v2.json")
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
  [ "$(jq -c '.methods | keys' "$SRC/../bench/robustness-params.json")" = '["geodesic-private","geodesic-robust"]' ] ||
    fail "the first freeze's methods changed"
  local shared
  shared=$(jq -r '.unseen_set.meshes[]' "${params[@]}" | sort | uniq -d)
  [ -z "$shared" ] || fail "the unseen sets share $shared"
  # Each set in a folder of its own.
  [ "$(jq -r '.unseen_set.folder' "${params[@]}" | sort -u | wc -l)" = 3 ] || fail "unseen sets share a folder"
}

case_robustness_analysis() {
  # The analysis of the robustness report on a results file whose numbers
  # are known: three methods, three trials at BER base + 0.01 t.
  command -v python3 >/dev/null || fail "python3 missing"
  python3 - "$WORK/r.json" <<'PY' || fail "could not write the input"
import json, sys
cells = []
for m, base in (("old-a", 0.30), ("old-b", 0.10), ("new", 0.02)):
    for t in range(3):
        att = [{"attack": "none", "level": "", "ber": 0.0}]
        for a, l in (("noise", "0.1"), ("remesh", "1"), ("crop", "10"), ("chain", "simplify:50")):
            att.append({"attack": a, "level": l, "ber": base + 0.01 * t})
        cells.append({"id": f"{m}_t{t}", "method": m, "mesh": "x.off",
                      "operating_point": "geometric", "trial": t, "attacks": att,
                      "mrms_percent": 0.01 * (t + 1), "hausdorff_percent": 0.1,
                      "msdm2": 0.1 + 0.01 * t})
cells.append({"id": "new_f", "method": "new", "mesh": "y.off", "operating_point": "geometric",
              "trial": 0, "error": "boom"})
json.dump({"config": "synthetic", "cells": cells, "cells_in_config": 12, "partial": True},
          open(sys.argv[1], "w"))
PY
  python3 "$SRC/../bench/robustness-analysis.py" "$WORK/r.json" --new new >"$WORK/a.md" 2>"$WORK/err" ||
    fail "analysis failed: $(cat "$WORK/err")"
  # new: 0.02, 0.03, 0.04: mean 0.030, upper 0.03 + 2.920 * 0.01 / sqrt(3) = 0.047.
  grep -q "^| isotropic remeshing x1, x2 | 0.05 | 0.310 (0.327, n=3) | 0.110 (0.127, n=3) | 0.030 (0.047, n=3) ✓ |" "$WORK/a.md" ||
    fail "remeshing row: $(grep remeshing "$WORK/a.md" | head -1)"
  # cropping 10 %: goal 0.02, upper bound 0.047: not met.
  grep "^| cropping 10 %" "$WORK/a.md" | head -1 | grep -q "✓" && fail "cropping 10 % marked as met"
  grep -q "^| failed cells (no BER) | | 0 | 0 | 1 |" "$WORK/a.md" || fail "failed cells not counted"
  grep -q "^| chains | old-b | 0.110 | 0.030 | -0.080 (-0.080, -0.080) | 3 |" "$WORK/a.md" || fail "paired row"
  grep -q "10 of 12 cells (partial run); 1 failed." "$WORK/a.md" || fail "counts"
  grep -q "Error correction" "$WORK/a.md" && fail "an error-correction table without ecc rows"
  # Imperceptibility: new's three cells, MRMS 0.01-0.03, MSDM2 0.10-0.12,
  # mean / maximum; its largest MSDM2 is trial 2's.
  grep -q "^| new | geometric | 3 | 0.0200 / 0.0300 | 0.100 / 0.100 | 0.110 / 0.120 |" "$WORK/a.md" ||
    fail "imperceptibility row: $(grep '^| new | geometric' "$WORK/a.md")"
  grep -q "^| new | new_t2 | 0.0300 | 0.100 | 0.120 |" "$WORK/a.md" || fail "largest MSDM2 row"
  # With error correction: one reading at raw BER 0.04 that did not decode
  # must be named; one at 0.20 that did not is no violation.
  python3 - "$WORK/r.json" "$WORK/e.json" <<'PY' || fail "could not write the ecc input"
import json, sys
r = json.load(open(sys.argv[1]))
for c in r["cells"]:
    for a in c.get("attacks", []):
        a["decoded_ok"] = a["ber"] <= 0.05
r["cells"][6]["attacks"][1].update(ber=0.04, decoded_ok=False)
r["cells"][0]["attacks"][1].update(ber=0.20, decoded_ok=False)
json.dump(r, open(sys.argv[2], "w"))
PY
  python3 "$SRC/../bench/robustness-analysis.py" "$WORK/e.json" --new new >"$WORK/e.md" 2>"$WORK/err" ||
    fail "ecc analysis failed: $(cat "$WORK/err")"
  # new: 3 cells x 5 readings, all at BER <= 0.05, one not decoded.
  grep -q "^| new | geometric | 15 | 15 | 14 | 1 | 14 |" "$WORK/e.md" ||
    fail "ecc row of new: $(grep '^| new' "$WORK/e.md")"
  grep -q "^| old-a | geometric | 15 | 3 | 3 | 0 | 3 |" "$WORK/e.md" ||
    fail "ecc row of old-a: $(grep '^| old-a' "$WORK/e.md")"
  grep -q "^- new_t0: noise:0.1, raw BER 0.040" "$WORK/e.md" || fail "the miss is not named: $(cat "$WORK/e.md")"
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

case_method_descriptions() {
  # `meshmark methods --json` against what the filters do: without
  # --strength each method embeds at its described default (cho-var used
  # 0.02, cho-mean's), reports it, and writes the bytes that the default
  # given explicitly writes.
  expect_exit 0 $MM methods --json
  cp "$WORK/out" "$WORK/methods.json"
  [ "$(jq '.methods | length' "$WORK/methods.json")" = 8 ] || fail "not 8 methods"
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

# png_size FILE: "WIDTHxHEIGHT" from the PNG header, or fails.
png_size() {
  [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$1 is not a PNG"
  local w h
  w=$(od -An -tu1 -j16 -N4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
  h=$(od -An -tu1 -j20 -N4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
  echo "${w}x${h}"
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
  # A picture is no blank page: a rendered mesh compresses worse than white.
  [ "$(stat -c %s "$WORK/d.png")" -gt 20000 ] || fail "the displacement picture is nearly empty"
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

case_bench_every_cell_fails() {
  # A bench that measured nothing is a failure (exit 1), not a report.
  cat >"$WORK/fail.json" <<JSON
{ "name": "unreachable", "trials": 1, "samples": 1000, "mesh_dir": "$DATA", "meshes": ["cow.off"],
  "methods": ["cho-mean"], "attacks": [],
  "operating_points": [ { "name": "impossible", "metric": "mrms", "target": 1e-9 } ] }
JSON
  expect_exit 1 $MM bench "$WORK/fail.json" --out "$WORK/fb" -q
  grep -q "every cell failed" "$WORK/err" || fail "no reason given: $(cat "$WORK/err")"
  # Integers of the configuration are checked before they are converted.
  for bad in '"trials": 1e300' '"trials": 2.5' '"bits": -3' '"seed": "x"' '"samples": 1e9'; do
    printf '{ "name": "b", %s, "mesh_dir": "%s", "meshes": ["cow.off"], "methods": ["cho-mean"], "attacks": [] }' \
      "$bad" "$DATA" >"$WORK/badint.json"
    expect_exit 2 $MM bench "$WORK/badint.json" --out "$WORK/bi" -q
    grep -q "must be an integer" "$WORK/err" || fail "$bad: $(cat "$WORK/err")"
  done
}

# A small catalogue for the batch cases: two models of the same base name
# in two folders (a/cow.off, b/cow.ply), and a third.
make_catalogue() {
  mkdir -p "$WORK/job/cat/a" "$WORK/job/cat/b"
  cp "$DATA/elephant.off" "$WORK/job/cat/a/cow.off"
  $MM attack reorder -i "$DATA/cow.off" -o "$WORK/job/cat/b/cow.ply" -q || fail "reorder"
  cp "$DATA/camel.off" "$WORK/job/cat/a/camel.off"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
}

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
  # 65 licensees need more than 64 bits.
  job "$(jq -cn '[range(65) | "l\(.)"]')"
  expect_exit 2 $MM batch "$j" -q
  grep -q "raise \"bits\"" "$WORK/err" || fail "too many licensees: $(cat "$WORK/err")"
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
  python3 -c 'import csv,sys; r=list(csv.reader(open(sys.argv[1]))); assert len(r) == 7 and all(len(x) == 8 for x in r), r' \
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
  for attempt in 1 2 3 4; do
    # Within 5-30 % of the uninterrupted time: each attempt does at most
    # that much of what is left, so that the later ones are still killed.
    local at
    at=$(awk -v t=$total -v r=$((RANDOM % 250 + 50)) 'BEGIN { printf "%.3f", t * r / 1e6 }')
    echo "kill after ${at} s of ${total} ms" >&2
    $MM batch "$WORK/job/run.json" -q --jobs 2 >/dev/null 2>&1 &
    local pid=$!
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

case_trace_trials_quick() {
  expect_exit 0 $MM trace-trials --method cho-mean --trials 40 --mesh-dir "$DATA" \
    --meshes cow.off camel.off --licensees 20 --out "$WORK/tt" --jobs 2 -q
  for f in report.md summary.json trials.csv; do [ -s "$WORK/tt/$f" ] || fail "no $f"; done
  [ "$(jq .wrong_accusations "$WORK/tt/summary.json")" = 0 ] || fail "an innocent was accused"
  [ "$(jq '[.bounds[] | select(.within | not)] | length' "$WORK/tt/summary.json")" = 0 ] ||
    fail "a measured rate exceeds its bound"
  [ "$(($(wc -l <"$WORK/tt/trials.csv") - 1))" = 40 ] || fail "not 40 trials"
  expect_exit 2 $MM trace-trials --method normal-bins --mesh-dir "$DATA" --out "$WORK/tt2"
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

case_null_trials_quick() {
  # The p-value's validation runner: a report, and the same trials whatever
  # the number of threads.
  for j in 1 2; do
    expect_exit 0 $MM null-trials --method cho-mean --trials 120 --mesh-dir "$DATA" \
      --meshes cow.off camel.off --out "$WORK/nt$j" --jobs $j -q
  done
  for f in report.md summary.json null.csv; do [ -s "$WORK/nt1/$f" ] || fail "no $f"; done
  cmp "$WORK/nt1/null.csv" "$WORK/nt2/null.csv" >/dev/null || fail "null trials depend on --jobs"
  [ "$(jq .trials "$WORK/nt1/summary.json")" = 120 ] || fail "not 120 trials"
  jq -e '.ks_p_value >= 0 and .ks_p_value <= 1' "$WORK/nt1/summary.json" >/dev/null || fail "KS p"
  expect_exit 2 $MM null-trials --method no-such --mesh-dir "$DATA" --out "$WORK/x"
}

# A bumpy sphere of quads (triangles at the poles) with texture
# coordinates and rough radial normals, as an OBJ: 4,514 vertices, 4,608 faces.
make_blob_obj() {
  awk 'BEGIN {
    pi = atan2(0, -1); nu = 96; nv = 48
    for (j = 1; j < nv; j++) for (i = 0; i < nu; i++) {
      th = 2 * pi * i / nu; ph = pi * j / nv
      r = 1 + 0.25 * sin(3 * th) * cos(2 * ph) + 0.15 * cos(5 * ph) + 0.1 * sin(7 * th + ph)
      x = sin(ph) * cos(th); y = sin(ph) * sin(th); z = cos(ph)
      printf "v %.9f %.9f %.9f\n", r * x, r * y, r * z
      vt = vt sprintf("vt %.6f %.6f\n", i / nu, j / nv)
      vn = vn sprintf("vn %.6f %.6f %.6f\n", x, y, z)
    }
    printf "v 0 0 %.9f\nv 0 0 %.9f\n", 1.25, -(1 + 0.15 * cos(5 * pi))
    printf "%svt 0.5 0\nvt 0.5 1\n%svn 0 0 1\nvn 0 0 -1\n", vt, vn
    top = (nv - 1) * nu + 1; bot = top + 1
    for (j = 0; j < nv - 2; j++) for (i = 0; i < nu; i++) {
      a = j * nu + i + 1; b = j * nu + (i + 1) % nu + 1; c = (j + 1) * nu + (i + 1) % nu + 1; d = (j + 1) * nu + i + 1
      printf "f %d/%d/%d %d/%d/%d %d/%d/%d %d/%d/%d\n", a, a, a, d, d, d, c, c, c, b, b, b
    }
    base = (nv - 2) * nu
    for (i = 0; i < nu; i++) {
      a = i + 1; b = (i + 1) % nu + 1
      printf "f %d/%d/%d %d/%d/%d %d/%d/%d\n", top, top, top, a, a, a, b, b, b
      a = base + (i + 1) % nu + 1; b = base + i + 1
      printf "f %d/%d/%d %d/%d/%d %d/%d/%d\n", bot, bot, bot, a, a, a, b, b, b
    }
  }' >"$1"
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
  # meshmark embed --keep-structure writes the same kind of copy; without it
  # the sanitized triangle mesh. Both read back.
  local one="$WORK/one.obj" tri="$WORK/tri.obj"
  printf 'keep structure key' >"$WORK/job/key.bin"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$in" -o "$one" --keep-structure -q --json
  [ "$(json_field .keep_structure)" = true ] || fail "keep_structure not reported"
  [ "$(grep -Ec '^f [^ ]+ [^ ]+ [^ ]+ [^ ]+$' "$one")" = 4416 ] || fail "embed --keep-structure: the quads did not stay quads"
  cmp <(grep '^vt' "$in" | awk '{ printf "%.6f %.6f\n", $2, $3 }') \
    <(grep '^vt' "$one" | awk '{ printf "%.6f %.6f\n", $2, $3 }') >/dev/null || fail "embed --keep-structure: texture coordinates changed"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$in" -o "$tri" -q
  [ "$(grep -Ec '^f [^ ]+ [^ ]+ [^ ]+ [^ ]+$' "$tri")" = 0 ] || fail "embed: the sanitized copy has quads"
  # The same marked points in both (Cho's own misses on this small blob, a
  # bit for some keys, are the same): the same bits read, and detected.
  local bitsOne
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/job/key.bin" -i "$one" --expect 0123456789abcdef --json -q
  bitsOne=$(json_field .bits)
  [ "$(json_field .detected)" = true ] || fail "embed --keep-structure: not detected: $(cat "$WORK/out")"
  expect_exit 0 $MM extract --method cho-mean --key-file "$WORK/job/key.bin" -i "$tri" --expect 0123456789abcdef --json -q
  [ "$(json_field .bits)" = "$bitsOne" ] || fail "the two copies read differently"
}

case_remesh_crash_is_an_error() {
  # CGAL 5.5's isotropic remeshing crashed (SIGSEGV) on dragon_vrip_res3 at
  # edge factor 2 (found by the trace trials): now an error of the attack,
  # never a signal of the command.
  $MM attack remesh:2 -i "$DATA/dragon_vrip_res3.ply.gz" -o "$WORK/r.vtp" -q >"$WORK/out" 2>"$WORK/err"
  local rc=$?
  [ $rc = 0 ] || [ $rc = 1 ] || fail "remesh:2 on dragon_vrip_res3: exit $rc: $(cat "$WORK/err")"
  if [ $rc = 1 ]; then
    grep -q "isotropic remeshing failed" "$WORK/err" || fail "no reason given: $(cat "$WORK/err")"
    [ ! -e "$WORK/r.vtp" ] || fail "a failed attack wrote its output"
  fi
  expect_exit 0 $MM attack remesh:1 -i "$DATA/cow.off" -o "$WORK/c.vtp" -q
  # VTK's subdivision filters refuse a non-manifold mesh: an error of the
  # attack that says so (exit 1), not "nothing to write" (exit 4).
  for s in midpoint loop; do
    expect_exit 1 $MM attack subdivide:$s -i "$DATA/dragon_vrip_res3.ply.gz" -o "$WORK/s.vtp" -q
    grep -q "non-manifold" "$WORK/err" || fail "subdivide:$s: $(cat "$WORK/err")"
  done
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

case_bench_average() {
  # Collusion in the bench: a second copy under another payload, averaged;
  # about half the bits differ between two payloads, so the BER against
  # either is near 1/4.
  cat >"$WORK/avg.json" <<JSON
{ "name": "avg", "trials": 1, "samples": 5000, "mesh_dir": "$DATA", "meshes": ["camel.off"],
  "methods": ["cho-mean"], "attacks": ["average"],
  "operating_points": [ { "name": "geometric", "metric": "mrms", "target": 0.02 } ] }
JSON
  expect_exit 0 $MM bench "$WORK/avg.json" --out "$WORK/avg" -q --json
  jq -e '.cells[0].attacks[] | select(.attack == "average") | .ber > 0.1 and .ber < 0.45' \
    "$WORK/avg/results.json" >/dev/null || fail "average: $(jq -c '.cells[0].attacks' "$WORK/avg/results.json")"
  grep -q "average 0.5" "$WORK/avg/report.md" || fail "the report has no average row"
  # With error correction the second copy's payload is as short as the
  # first's (it used to have the raw length, and every such row failed).
  jq '.ecc = true | .bits = 64' "$WORK/avg.json" >"$WORK/avg-ecc.json"
  expect_exit 0 $MM bench "$WORK/avg-ecc.json" --out "$WORK/avg-ecc" -q
  jq -e '.cells[0].attacks[] | select(.attack == "average") | (.error | not) and .ber > 0.1 and .ber < 0.45' \
    "$WORK/avg-ecc/results.json" >/dev/null || fail "average with ecc: $(jq -c '.cells[0].attacks' "$WORK/avg-ecc/results.json")"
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

case_surface_private() {
  # The surface bumps, private: the record written at embedding, the same
  # bytes with 1 and 2 threads, the clean copy read exactly, then copies
  # after crop 30 % + QEM 50 %, remeshing and smoothing, and QEM 50 % +
  # noise 0.1 % + a similarity, read through the record (each at BER
  # <= 0.05 on camel, 9,770 vertices, a mesh no parameter was chosen on); the record
  # is refused with another key or once edited, and required.
  local P=0123456789abcdef K=(--key-file "$WORK/key") R=(--record "$WORK/sp.json")
  expect_exit 0 $MM embed --method surface-private "${K[@]}" "${R[@]}" --payload $P --threads 1 \
    -i "$DATA/camel.off" -o "$WORK/sp.vtp" --json
  [ "$(json_field .unreached_bits)" = 0 ] || fail "unreached bits"
  expect_exit 0 $MM embed --method surface-private "${K[@]}" --record "$WORK/sp2.json" --payload $P \
    --threads 2 -i "$DATA/camel.off" -o "$WORK/sp2.vtp"
  cmp -s "$WORK/sp.vtp" "$WORK/sp2.vtp" || fail "2 threads wrote other bytes"
  cmp -s "$WORK/sp.json" "$WORK/sp2.json" || fail "2 threads wrote another record"
  jq -e '.format == "meshmark-surface-private-record" and .version == 2 and .layers == 1 and
    (.centres | length) == 192 and .assignment == "spread" and (.mac | length) > 0 and
    (.smoothing | length) == 2' "$WORK/sp.json" >/dev/null || fail "no record"
  expect_exit 0 $MM extract --method surface-private "${K[@]}" "${R[@]}" -i "$WORK/sp.vtp" \
    --expect $P --json
  [ "$(json_field .ber)" = 0 ] || fail "BER $(json_field .ber) on the clean copy"
  [ "$(json_field .num_bits)" = 64 ] || fail "N is not the record's"
  [ "$(json_field .registration.patches_read)" = 192 ] || fail "not every patch read"
  local chain
  for chain in "crop:30 simplify:50" "remesh:1 smooth:5" "simplify:50 noise:0.1 similarity"; do
    # shellcheck disable=SC2086
    expect_exit 0 $MM attack $chain --seed 4 -i "$WORK/sp.vtp" -o "$WORK/spa.vtp"
    expect_exit 0 $MM extract --method surface-private "${K[@]}" "${R[@]}" -i "$WORK/spa.vtp" \
      --expect $P --json
    awk -v b="$(json_field .ber)" 'BEGIN { exit !(b <= 0.05) }' || fail "BER $(json_field .ber) after $chain"
    [ "$(json_field .detected)" = true ] || fail "not detected after $chain"
  done
  printf 'another key' >"$WORK/k2"
  expect_exit 3 $MM extract --method surface-private --key-file "$WORK/k2" "${R[@]}" -i "$WORK/sp.vtp"
  grep -q "authenticate" "$WORK/err" || fail "no MAC reason for another key"
  sed 's/"bits": 64/"bits": 63/' "$WORK/sp.json" >"$WORK/sp3.json"
  expect_exit 3 $MM extract --method surface-private "${K[@]}" --record "$WORK/sp3.json" -i "$WORK/sp.vtp"
  head -c 300 "$WORK/sp.json" >"$WORK/sp4.json"
  expect_exit 3 $MM extract --method surface-private "${K[@]}" --record "$WORK/sp4.json" -i "$WORK/sp.vtp"
  expect_exit 2 $MM extract --method surface-private "${K[@]}" -i "$WORK/sp.vtp"
  # A copy marked by the first version (record version 1: one layer, the
  # patches by a plain key permutation; data/fixtures/surface-private-v1,
  # made by commit 15cc406 from the fetched cow) still reads through its
  # record as it did (every bit at soft +-1), and another version is refused.
  local V1="$SRC/fixtures/surface-private-v1"
  gunzip -c "$V1/cow-v1.record.json.gz" >"$WORK/v1.json"
  jq -e '.version == 1 and (has("layers") | not)' "$WORK/v1.json" >/dev/null || fail "not a v1 record"
  expect_exit 0 $MM extract --method surface-private --key-file "$V1/key" --record "$WORK/v1.json" \
    -i "$V1/cow-v1.ply.gz" --bits 16 --expect-message v1 --json
  [ "$(json_field .ber)" = 0 ] || fail "BER $(json_field .ber) on the version 1 copy"
  [ "$(json_field .message)" = v1 ] || fail "the version 1 copy's text is not read"
  # 47 of its 48 patches, as version 1 read them (one is too thin to fit).
  [ "$(json_field .registration.patches_read)" = 47 ] || fail "not the version 1 patches read"
  jq -e '[.soft[] | if . < 0 then -. else . end] | min > 0.9' "$WORK/out" >/dev/null || fail "a version 1 bit reads weakly"
  sed 's/"version": 1/"version": 3/' "$WORK/v1.json" >"$WORK/v3.json"
  expect_exit 3 $MM extract --method surface-private --key-file "$V1/key" --record "$WORK/v3.json" \
    -i "$V1/cow-v1.ply.gz"
  grep -q "versions 1 to 2" "$WORK/err" || fail "no reason for a record of another version"
  expect_exit 2 $MM embed --method surface-private "${K[@]}" --payload $P -i "$DATA/camel.off" -o "$WORK/x.vtp"
  [ ! -e "$WORK/x.vtp" ] || fail "an embedding without --record wrote its output"
  # 512 bits on elephant's 2,775 vertices: patches of about 5 vertices, too
  # few to fit; the bits that cannot read back are counted and warned of.
  expect_exit 0 $MM embed --method surface-private "${K[@]}" --record "$WORK/big.json" --bits 512 \
    --payload "$(printf '%0128x' 7)" -i "$DATA/elephant.off" -o "$WORK/big.vtp" --json
  [ "$(json_field .unreached_bits)" -gt 100 ] || fail "unreadable bits not counted"
  grep -q "will read as noise" "$WORK/err" || fail "no warning for unreadable bits"
}

case_split_seams() {
  # camel in two pieces that meet at a split seam (copies of the seam's
  # vertices, as texture seams come). A method that moves the copies apart
  # is warned about, with the fix; --merge-points --keep-structure then
  # writes the same vertices with the seam closed, and reads back;
  # cho-mean and surface-private keep the copies together.
  local P=0123456789abcdef K=(--key-file "$WORK/key")
  expect_exit 0 $MM attack -i "$DATA/camel.off" -o "$WORK/c.off" reorder
  python3 - "$WORK/c.off" "$WORK/split.off" <<'PY' || fail "could not split the mesh"
import sys
words = open(sys.argv[1]).read().split()
nv, nf = int(words[1]), int(words[2])
xyz = [tuple(map(float, words[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
at = 4 + 3 * nv
tri = [tuple(map(int, words[at + 4 * f + 1:at + 4 * f + 4])) for f in range(nf)]
east = [sum(xyz[v][0] for v in t) >= 0 for t in tri]
west_uses = {v for t, e in zip(tri, east) if not e for v in t}
east_uses = {v for t, e in zip(tri, east) if e for v in t}
shared = sorted(west_uses & east_uses)
copy = {v: nv + k for k, v in enumerate(shared)}
with open(sys.argv[2], "w") as out:
    out.write("OFF\n%d %d 0\n" % (nv + len(shared), nf))
    for p in xyz + [xyz[v] for v in shared]:
        out.write("%r %r %r\n" % p)
    for t, e in zip(tri, east):
        out.write("3 %d %d %d\n" % tuple(copy.get(v, v) if e else v for v in t))
assert len(shared) > 50, len(shared)
PY
  expect_exit 0 $MM info -i "$WORK/split.off" --json
  [ "$(json_field .as_read.coincident_vertices)" -gt 50 ] || fail "info counts no coincident vertex"
  expect_exit 0 $MM info -i "$WORK/split.off" --merge-points --json
  [ "$(json_field .sanitized.coincident_vertices)" = 0 ] || fail "merged, yet coincident vertices"
  expect_exit 0 $MM embed --method geodesic-var "${K[@]}" --payload $P -i "$WORK/split.off" \
    -o "$WORK/g.vtp" --json
  [ "$(json_field .coincident_vertices)" -gt 50 ] || fail "the copies were not counted"
  [ "$(json_field .seams_opened)" -gt 0 ] || fail "geodesic-var opened no seam"
  grep -q "split seams" "$WORK/err" || fail "no warning for the opened seams"
  grep -q -- "--merge-points --keep-structure" "$WORK/err" || fail "the warning names no fix"
  expect_exit 0 $MM embed --method geodesic-var "${K[@]}" --payload $P -i "$WORK/split.off" \
    -o "$WORK/gm.off" --merge-points --keep-structure
  ! grep -q "split seams" "$WORK/err" || fail "a warning with --merge-points"
  python3 - "$WORK/split.off" "$WORK/gm.off" <<'PY' || fail "the welded copy opened a seam"
import sys
def read(path):
    w = open(path).read().split()
    nv = int(w[1])
    return [tuple(map(float, w[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
a, b = read(sys.argv[1]), read(sys.argv[2])
assert len(a) == len(b), (len(a), len(b))
first, moved = {}, 0
for i, p in enumerate(a):
    j = first.setdefault(p, i)
    if j != i:
        assert b[i] == b[j], (i, j, b[i], b[j])
    moved += b[i] != p
assert moved > 100, moved
PY
  expect_exit 0 $MM extract --method geodesic-var "${K[@]}" --merge-points --expect $P \
    -i "$WORK/gm.off" --json
  [ "$(json_field .ber)" = 0 ] || fail "the welded copy read BER $(json_field .ber)"
  # A batch says so too, once per model.
  mkdir -p "$WORK/job"
  cp "$WORK/split.off" "$WORK/job/split.off"
  for m in geodesic-var cho-mean; do
    printf '{ "kind": "embed", "inputs": ["split.off"], "out": "out-%s", "key_file": "../key",\n  "licensees": ["ann", "ben"], "method": "%s" }\n' $m $m >"$WORK/job/$m.json"
    expect_exit 0 $MM batch "$WORK/job/$m.json" --jobs 1 --json
  done
  [ "$(grep -c "split seams" "$WORK/err")" = 0 ] || fail "batch cho-mean: a seam warning"
  expect_exit 0 $MM batch "$WORK/job/geodesic-var.json" --jobs 1 --json
  [ "$(jq -r .copies_made "$WORK/out")" = 0 ] || fail "the rerun remade copies"
  rm -rf "$WORK/job/out-geodesic-var"
  expect_exit 0 $MM batch "$WORK/job/geodesic-var.json" --jobs 1 --json
  [ "$(grep -c "split seams" "$WORK/err")" = 1 ] || fail "batch: not one seam warning for the model"
  # "merge_points": the copies are marked on the welded surface, keep the
  # file's vertices with the seams closed, and trace to their licensee.
  printf '{ "kind": "embed", "inputs": ["split.off"], "out": "out-m", "key_file": "../key",\n  "licensees": ["ann", "ben"], "method": "geodesic-var", "merge_points": true }\n' >"$WORK/job/m.json"
  expect_exit 0 $MM batch "$WORK/job/m.json" --jobs 1 --json
  ! grep -q "split seams" "$WORK/err" || fail "batch merge_points: a seam warning"
  local copy="$WORK/job/out-m/split.off/ben.off"
  [ -s "$copy" ] || fail "no copy $copy"
  python3 - "$WORK/split.off" "$copy" <<'PY' || fail "a batch copy opened a seam"
import sys
def read(path):
    w = open(path).read().split()
    return [tuple(map(float, w[4 + 3 * i:7 + 3 * i])) for i in range(int(w[1]))]
a, b = read(sys.argv[1]), read(sys.argv[2])
assert len(a) == len(b), (len(a), len(b))
first = {}
for i, p in enumerate(a):
    j = first.setdefault(p, i)
    assert b[i] == b[j], (i, j)
PY
  expect_exit 0 $MM trace -i "$copy" --registry "$WORK/job/out-m/registry.sqlite" --key-file "$WORK/key" --json
  [ "$(json_field .licensee)" = ben ] || fail "the welded copy traced to $(jq -c .licensee "$WORK/out")"
  for m in cho-mean surface-private; do
    local rec=()
    [ $m = surface-private ] && rec=(--record "$WORK/k.json")
    expect_exit 0 $MM embed --method $m "${K[@]}" --payload $P -i "$WORK/split.off" \
      -o "$WORK/k.vtp" "${rec[@]}" --json
    [ "$(json_field .seams_opened)" = 0 ] || fail "$m opened $(json_field .seams_opened) seams"
    ! grep -q "split seams" "$WORK/err" || fail "$m: a warning, with no seam opened"
  done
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

case_bench_chain_ecc() {
  # Attack chains and error correction in the bench: a 64-bit payload in
  # 172 raw bits through simplify 50 % + noise 0.1 % + a similarity; the
  # rows say whether the payload came back; a chain with an unknown step,
  # or one given as a plain attack, is refused before any work.
  cat >"$WORK/ch.json" <<JSON
{ "name": "ch", "trials": 1, "samples": 5000, "bits": 172, "ecc": true, "mesh_dir": "$DATA",
  "meshes": ["bunny00.off"], "methods": ["geodesic-robust"],
  "attacks": [ { "name": "chain", "levels": ["simplify:50+noise:0.1+similarity"] } ],
  "operating_points": [ { "name": "geometric", "metric": "mrms", "target": 0.02 } ] }
JSON
  expect_exit 0 $MM bench "$WORK/ch.json" --out "$WORK/ch" -q --json
  local row; row=$(jq -c '.cells[0].attacks[] | select(.attack == "chain")' "$WORK/ch/results.json")
  echo "$row" | jq -e '.level == "simplify:50+noise:0.1+similarity" and .ber < 0.1 and
    .payload_ok == true and .decoded_ok == true and .vertices < 20000' >/dev/null ||
    fail "chain row: $row"
  jq -e '.ecc == true and .cells[0].payload != null' "$WORK/ch/results.json" >/dev/null ||
    fail "results.json lacks ecc"
  [ "$(jq -r '.cells[0].payload | length' "$WORK/ch/results.json")" = 16 ] ||
    fail "not a 64-bit payload"
  grep -q "payload decoded right (ECC), attacked | 1 of 1" "$WORK/ch/report.md" ||
    fail "the report has no decoding row"
  sed 's/noise:0.1+similarity/nosuch:3/' "$WORK/ch.json" >"$WORK/ch2.json"
  expect_exit 2 $MM bench "$WORK/ch2.json" --out "$WORK/ch2" -q
  grep -q "nosuch" "$WORK/err" || fail "no reason for the unknown chain step"
  sed 's/"simplify:50+noise:0.1+similarity"/"simplify"/' "$WORK/ch.json" >"$WORK/ch3.json"
  expect_exit 2 $MM bench "$WORK/ch3.json" --out "$WORK/ch3" -q
  sed 's/"ecc": true/"ecc": 1/' "$WORK/ch.json" >"$WORK/ch4.json"
  expect_exit 2 $MM bench "$WORK/ch4.json" --out "$WORK/ch4" -q
  [ ! -e "$WORK/ch2/results.json" ] || fail "a refused config wrote results"
}

# ---------------------------------------------- the registry is evidence

# evidence_job DIR LICENSEES-JSON [EXTRA-JSON]: a cho-mean embed job over
# one small model in DIR (key DIR/key.bin, registry DIR/out/registry.sqlite).
evidence_job() {
  mkdir -p "$1/cat"
  [ -e "$1/cat/cow.off" ] || cp "$DATA/cow.off" "$1/cat/cow.off"
  [ -e "$1/key.bin" ] || head -c 32 /dev/urandom >"$1/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": %s, "method": "cho-mean" %s }\n' \
    "$2" "${3:-}" >"$1/job.json"
}
sha() { sha256sum "$1" | cut -d' ' -f1; }

case_registry_no_downgrade() {
  # Rows edited, then the version set back to 1 (or ' 1'): refused, never
  # upgraded; an upgrade only by `registry upgrade`, which refuses a file
  # that claims version 1 but carries MACs. A swapped codeword never
  # accuses an innocent.
  evidence_job "$WORK/e" '["acme", "globex"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q
  local reg="$WORK/e/out/registry.sqlite" k="$WORK/e/key.bin"
  local ca cg
  ca=$(sqlite3 "$reg" "SELECT codeword FROM copies WHERE licensee = 'acme'")
  cg=$(sqlite3 "$reg" "SELECT codeword FROM copies WHERE licensee = 'globex'")
  for v in "1" " 1" "2" "3" "4 " "04"; do
    cp "$reg" "$WORK/d.sqlite"
    sqlite3 "$WORK/d.sqlite" "UPDATE copies SET codeword = CASE licensee WHEN 'acme' THEN '$cg' ELSE '$ca' END;
      UPDATE meta SET value = '$v' WHERE name = 'schema_version'"
    local before; before=$(sha "$WORK/d.sqlite")
    expect_exit 3 $MM registry list --registry "$WORK/d.sqlite" --key-file "$k"
    expect_exit 3 $MM trace -i "$WORK/e/out/cat/cow.off/acme.off" --registry "$WORK/d.sqlite" --key-file "$k"
    expect_exit 3 $MM registry upgrade "$WORK/d.sqlite" --key-file "$k"
    [ "$(sha "$WORK/d.sqlite")" = "$before" ] || fail "version '$v': the refused registry was written"
    [ ! -e "$WORK/d.sqlite.v1.bak" ] || fail "a refused upgrade left a backup"
  done
  # Swapped codewords without the downgrade: refused too.
  cp "$reg" "$WORK/s.sqlite"
  sqlite3 "$WORK/s.sqlite" "UPDATE copies SET codeword = CASE licensee WHEN 'acme' THEN '$cg' ELSE '$ca' END"
  expect_exit 3 $MM trace -i "$WORK/e/out/cat/cow.off/acme.off" --registry "$WORK/s.sqlite" --key-file "$k"
  grep -q "modified outside meshmark" "$WORK/err" || fail "swapped codewords: $(cat "$WORK/err")"
  # A genuine version-1 registry: refused until upgraded; the upgrade says
  # that none of its rows could be verified, and keeps the old file.
  sqlite3 "$WORK/v1.sqlite" <"$SRC/registry-v1.sql" || fail "cannot make the version-1 file"
  expect_exit 3 $MM registry list --registry "$WORK/v1.sqlite" --key-file "$k"
  grep -q "schema version 1.*registry upgrade" "$WORK/err" || fail "v1 not sent to upgrade: $(cat "$WORK/err")"
  expect_exit 0 $MM registry upgrade "$WORK/v1.sqlite" --key-file "$k" --json
  [ "$(json_field .verified)" = false ] || fail "a version-1 upgrade claims verified rows"
  [ "$(json_field .from_version)" = 1 ] || fail "from_version"
  grep -q "none of its rows" "$WORK/err" || fail "the upgrade does not say what it could not verify"
  [ -e "$WORK/v1.sqlite.v1.bak" ] || fail "the old file was not kept"
  expect_exit 0 $MM registry export --registry "$WORK/v1.sqlite" --key-file "$k"
  [ "$(json_field .schema_version)" = 4 ] || fail "not version 4 after the upgrade"
  [ "$(json_field '.copies | length')" = 2 ] || fail "the version-1 copies are lost"
  [ "$(json_field '.copies[0].codeword')" = 0123456789abcdef ] || fail "a version-1 value changed"
  expect_exit 3 $MM registry upgrade "$WORK/v1.sqlite" --key-file "$k"
  grep -q "already" "$WORK/err" || fail "upgrading twice: $(cat "$WORK/err")"
  # A version-3 registry (made by MeshMark 0.x before this schema): every
  # row and the digest verified, then upgraded; the same file with rows
  # edited, or with its version set to 1, is refused and left as it was.
  local k3="$SRC/registry-v3.key"
  sqlite3 "$WORK/v3.sqlite" <"$SRC/registry-v3.sql" || fail "cannot make the version-3 file"
  cp "$WORK/v3.sqlite" "$WORK/v3-edited.sqlite"
  cp "$WORK/v3.sqlite" "$WORK/v3-down.sqlite"
  expect_exit 3 $MM registry list --registry "$WORK/v3.sqlite" --key-file "$k3"
  expect_exit 0 $MM registry upgrade "$WORK/v3.sqlite" --key-file "$k3" --json
  [ "$(json_field .verified)" = true ] || fail "version 3 rows not verified"
  expect_exit 0 $MM registry list --registry "$WORK/v3.sqlite" --key-file "$k3" --json
  [ "$(json_field .copies)" = 4 ] || fail "version 3: copies lost"
  [ "$(json_field .reference_readings)" = 1 ] || fail "version 3: reference readings lost"
  sqlite3 "$WORK/v3-edited.sqlite" "UPDATE copies SET codeword = '0000000000000000' WHERE licensee = 'acme'"
  sqlite3 "$WORK/v3-down.sqlite" "UPDATE copies SET codeword = '0000000000000000' WHERE licensee = 'acme';
    UPDATE meta SET value = '1' WHERE name = 'schema_version'"
  for f in v3-edited v3-down; do
    local before; before=$(sha "$WORK/$f.sqlite")
    expect_exit 3 $MM registry upgrade "$WORK/$f.sqlite" --key-file "$k3"
    [ "$(sha "$WORK/$f.sqlite")" = "$before" ] || fail "$f: written"
  done
  grep -q "version 1 never had" "$WORK/err" || fail "downgraded v3: $(cat "$WORK/err")"
  expect_exit 3 $MM registry upgrade "$WORK/v3-edited.sqlite" --key-file "$k"
  grep -q "another key" "$WORK/err" || fail "another key: $(cat "$WORK/err")"
}

case_registry_tamper() {
  evidence_job "$WORK/e" '["ann", "ben"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q
  local reg="$WORK/e/out/registry.sqlite" k="$WORK/e/key.bin"
  expect_exit 0 $MM registry list --registry "$reg" --key-file "$k" --json
  [ "$(json_field '.copies')" = 2 ] || fail "registry list"
  [ "$(json_field '.reference_readings')" = 1 ] || fail "registry list: reference readings"
  json_field .head | grep -qE '^[0-9]+:[0-9a-f]{64}$' || fail "no head in the listing"
  expect_exit 0 $MM registry show ANN --registry "$reg" --key-file "$k" --json
  [ "$(json_field '.copies | length')" = 1 ] || fail "registry show ANN (names fold case)"
  local i=0 edit
  for edit in "UPDATE copies SET codeword = '0000000000000000' WHERE licensee = 'ann'" \
    "DELETE FROM copies WHERE licensee = 'ben'" \
    "INSERT INTO licensees(name, codeword_index, mac) VALUES('mallory', 7, '')" \
    "UPDATE meta SET value = '0123456789abcdef' WHERE name = 'key_fingerprint'" \
    "UPDATE reference_readings SET pattern = replace(pattern, '1', '2')" \
    "DELETE FROM reference_readings" \
    "DELETE FROM heads WHERE seq = (SELECT max(seq) FROM heads)" \
    "DELETE FROM heads WHERE seq = 1" \
    "UPDATE heads SET rows = rows + 1 WHERE seq = (SELECT max(seq) FROM heads)" \
    "UPDATE copies SET created = '2000-01-01T00:00:00Z'; DELETE FROM licensees WHERE name = 'ann'"; do
    i=$((i + 1))
    cp "$reg" "$WORK/t$i.sqlite"
    sqlite3 "$WORK/t$i.sqlite" "$edit" || fail "sqlite3: $edit"
    expect_exit 3 $MM registry list --registry "$WORK/t$i.sqlite" --key-file "$k"
    expect_exit 3 $MM batch "$WORK/e/job.json" -q --expect-head "$(sqlite3 "$reg" 'SELECT seq FROM heads ORDER BY seq DESC LIMIT 1'):$(printf '%064d' 0)"
  done
  printf 'not a database at all, but long enough to look like a file header...' >"$WORK/t0.sqlite"
  expect_exit 3 $MM registry list --registry "$WORK/t0.sqlite" --key-file "$k"
  expect_exit 3 $MM registry list --registry "$WORK/none.sqlite" --key-file "$k"
  [ ! -e "$WORK/none.sqlite" ] || fail "reading a missing registry created it"
  : >"$WORK/empty.sqlite"
  expect_exit 3 $MM registry list --registry "$WORK/empty.sqlite" --key-file "$k"
  grep -q "is empty: not a MeshMark registry" "$WORK/err" || fail "empty registry: $(cat "$WORK/err")"
  expect_exit 3 $MM trace -i "$WORK/e/cat/cow.off" --registry "$WORK/empty.sqlite" --key-file "$k"
  [ ! -s "$WORK/empty.sqlite" ] || fail "a trace wrote into an empty file"
  head -c 32 /dev/urandom >"$WORK/other.key"
  expect_exit 3 $MM registry list --registry "$reg" --key-file "$WORK/other.key"
  grep -q "another key" "$WORK/err" || fail "wrong key: $(cat "$WORK/err")"
}

case_registry_schema_checked() {
  # Anything but the registry's own tables and indexes (a trigger that
  # deletes mallory's rows inside the batch's transactions, a view, an
  # index, a table, a column): refused before anything is read or written.
  evidence_job "$WORK/e" '["ann"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q
  local reg="$WORK/e/out/registry.sqlite" k="$WORK/e/key.bin"
  cp "$reg" "$WORK/clean.sqlite"
  local change
  for change in "CREATE TRIGGER hide AFTER INSERT ON copies BEGIN DELETE FROM copies WHERE licensee = 'mallory'; END" \
    "CREATE VIEW v AS SELECT * FROM copies" \
    "CREATE INDEX i ON copies(codeword)" \
    "CREATE TABLE extra(x)" \
    "ALTER TABLE copies ADD COLUMN note TEXT NOT NULL DEFAULT ''" \
    "CREATE TEMP TABLE t(x); DROP TABLE meta; CREATE TABLE meta(name TEXT PRIMARY KEY, value TEXT NOT NULL, x)"; do
    cp "$WORK/clean.sqlite" "$reg"
    sqlite3 "$reg" "$change" 2>/dev/null || sqlite3 "$reg" "$change" || fail "sqlite3: $change"
    local before; before=$(sha "$reg")
    evidence_job "$WORK/e" '["ann", "mallory"]'
    expect_exit 3 $MM batch "$WORK/e/job.json" -q
    grep -q "does not have the registry's schema" "$WORK/err" || fail "$change: $(cat "$WORK/err")"
    [ "$(sha "$reg")" = "$before" ] || fail "$change: the registry was written"
    [ ! -e "$WORK/e/out/cat/cow.off/mallory.off" ] || fail "$change: a copy was issued"
    expect_exit 3 $MM trace -i "$WORK/e/out/cat/cow.off/ann.off" --registry "$reg" --key-file "$k"
  done
}

case_registry_names_and_links() {
  # A registry named like an SQLite URI is a plain file of that name; a
  # registry that is a symbolic link is refused; a registry is created
  # 0600 whatever the umask, and so are the records.
  evidence_job "$WORK/e" '["ann"]' ', "registry": "file:reg.sqlite?mode=memory"'
  (umask 000; $MM batch "$WORK/e/job.json" -q) || fail "batch with a URI-like registry name"
  [ -s "$WORK/e/file:reg.sqlite?mode=memory" ] || fail "the registry was not written to the file named"
  expect_exit 0 $MM registry list --registry "$WORK/e/file:reg.sqlite?mode=memory" --key-file "$WORK/e/key.bin" --json
  [ "$(json_field .copies)" = 1 ] || fail "URI-named registry: $(cat "$WORK/out")"
  [ "$(stat -c %a "$WORK/e/file:reg.sqlite?mode=memory")" = 600 ] || fail "registry mode $(stat -c %a "$WORK/e/file:reg.sqlite?mode=memory")"
  ln -s "file:reg.sqlite?mode=memory" "$WORK/e/link.sqlite"
  evidence_job "$WORK/e" '["ann"]' ', "registry": "link.sqlite"'
  expect_exit 3 $MM batch "$WORK/e/job.json" -q
  grep -q "symbolic link" "$WORK/err" || fail "a linked registry: $(cat "$WORK/err")"
  expect_exit 3 $MM registry list --registry "$WORK/e/link.sqlite" --key-file "$WORK/e/key.bin"
  # Records 0600, copies and reports as the umask says.
  mkdir -p "$WORK/p/cat"; cp "$DATA/cow.off" "$WORK/p/cat/"; head -c 32 /dev/urandom >"$WORK/p/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "surface-private" }' >"$WORK/p/job.json"
  (umask 022; $MM batch "$WORK/p/job.json" -q) || fail "private batch"
  [ "$(stat -c %a "$WORK/p/out/cat/cow.off/ann.record.json")" = 600 ] || fail "record mode"
  [ "$(stat -c %a "$WORK/p/out/registry.sqlite")" = 600 ] || fail "registry mode"
  [ "$(stat -c %a "$WORK/p/out/cat/cow.off/ann.off")" = 644 ] || fail "copy mode"
  [ "$(stat -c %a "$WORK/p/out/batch-report.json")" = 644 ] || fail "report mode"
  (umask 000; $MM embed --method surface-private --record "$WORK/r.json" --key-file "$WORK/key" \
    --message x -i "$DATA/cow.off" -o "$WORK/m.off" -q) || fail "embed"
  [ "$(stat -c %a "$WORK/r.json")" = 600 ] || fail "embed's record mode $(stat -c %a "$WORK/r.json")"
  [ "$(stat -c %a "$WORK/m.off")" = 666 ] || fail "embed's copy mode"
}

case_registry_rollback() {
  # An older, validly signed registry put back is refused by --expect-head
  # (batch and trace); `registry head` and every report give the head.
  evidence_job "$WORK/e" '["ann"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q --json
  local reg="$WORK/e/out/registry.sqlite" k="$WORK/e/key.bin" h1 h2
  h1=$(json_field .registry_head)
  expect_exit 0 $MM registry head --registry "$reg" --key-file "$k"
  [ "$(cat "$WORK/out")" = "$h1" ] || fail "registry head $(cat "$WORK/out") is not the batch's $h1"
  cp -p "$reg" "$WORK/old.sqlite"
  evidence_job "$WORK/e" '["ann", "ben"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q --json --expect-head "$h1"
  h2=$(json_field .registry_head)
  [ "$h1" != "$h2" ] || fail "the head did not move"
  [ "$(jq -r .registry_head "$WORK/e/out/batch-report.json")" = "$h2" ] || fail "report head"
  grep -q "Registry head after the job: $h2" "$WORK/e/out/batch-report.md" || fail "md head"
  expect_exit 0 $MM trace -i "$WORK/e/out/cat/cow.off/ben.off" --registry "$reg" --key-file "$k" --json --expect-head "$h1"
  [ "$(json_field .licensee)" = ben ] || fail "trace"
  [ "$(json_field .registry_head)" = "$h2" ] || fail "trace head"
  expect_exit 0 $MM trace -i "$WORK/e/out/cat/cow.off/ben.off" --registry "$reg" --key-file "$k" --expect-head "$h2"
  grep -q "at head $h2" "$WORK/out" || fail "trace's text does not give the head"
  # The old file put back.
  cp -p "$WORK/old.sqlite" "$reg"
  expect_exit 3 $MM trace -i "$WORK/e/out/cat/cow.off/ben.off" --registry "$reg" --key-file "$k" --expect-head "$h2"
  grep -q "older than the expected head" "$WORK/err" || fail "rollback: $(cat "$WORK/err")"
  local before; before=$(sha "$reg")
  expect_exit 3 $MM batch "$WORK/e/job.json" -q --expect-head "$h2"
  [ "$(sha "$reg")" = "$before" ] || fail "a refused batch wrote the registry"
  # A head of the same number with another digest: another history.
  expect_exit 3 $MM trace -i "$WORK/e/cat/cow.off" --registry "$reg" --key-file "$k" \
    --expect-head "${h1%%:*}:$(printf '%064d' 1)"
  grep -q "does not hold the expected head" "$WORK/err" || fail "forged head: $(cat "$WORK/err")"
  expect_exit 2 $MM trace -i "$WORK/e/cat/cow.off" --registry "$reg" --key-file "$k" --expect-head "nonsense"
  expect_exit 2 $MM batch "$WORK/e/job.json" -q --expect-head "7:abc"
  # A trace job reports the head too.
  mkdir -p "$WORK/e/s"; cp "$WORK/e/out/cat/cow.off/ann.off" "$WORK/e/s/"
  printf '{ "kind": "trace", "inputs": ["s/*"], "out": "t", "registry": "out/registry.sqlite", "key_file": "key.bin" }' >"$WORK/e/t.json"
  expect_exit 0 $MM batch "$WORK/e/t.json" -q --json --expect-head "$h1"
  [ "$(json_field .registry_head)" = "$h1" ] || fail "trace job head"
  grep -q "at head $h1" "$WORK/e/t/trace-report.md" || fail "trace report head"
  expect_exit 3 $MM batch "$WORK/e/t.json" -q --expect-head "$h2"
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

case_registry_disk_full() {
  # The registry's disk full (a file-size limit at its size) in the middle
  # of a batch: exit 4, the registry intact at its last commit, and the
  # job resumes.
  mkdir -p "$WORK/f/cat"
  python3 - "$WORK/f/cat/ball.off" <<'PY'
import math, sys
# A UV sphere of 40 x 20: about 800 vertices, a copy of a few tens of KB.
n, m = 40, 20
v = [(0.0, 0.0, 1.0)]
for i in range(1, m):
    t = math.pi * i / m
    for j in range(n):
        p = 2 * math.pi * j / n
        v.append((math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)))
v.append((0.0, 0.0, -1.0))
f = []
for j in range(n):
    f.append((0, 1 + j, 1 + (j + 1) % n))
for i in range(m - 2):
    for j in range(n):
        a, b = 1 + i * n + j, 1 + i * n + (j + 1) % n
        f += [(a, a + n, b), (b, a + n, b + n)]
last = len(v) - 1
for j in range(n):
    f.append((last, 1 + (m - 2) * n + (j + 1) % n, 1 + (m - 2) * n + j))
with open(sys.argv[1], "w") as out:
    out.write("OFF\n%d %d 0\n" % (len(v), len(f)))
    out.writelines("%.9f %.9f %.9f\n" % p for p in v)
    out.writelines("3 %d %d %d\n" % t for t in f)
PY
  head -c 32 /dev/urandom >"$WORK/f/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": ["l0"], "method": "cho-mean" }' >"$WORK/f/job.json"
  expect_exit 0 $MM batch "$WORK/f/job.json" -q
  local reg="$WORK/f/out/registry.sqlite" k="$WORK/f/key.bin"
  local size; size=$(stat -c %s "$reg")
  printf '{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin", "licensees": %s, "method": "cho-mean" }' \
    "$(jq -cn '[range(60) | "l\(.)"]')" >"$WORK/f/job.json"
  ( ulimit -f $((size / 1024)); $MM batch "$WORK/f/job.json" -q --jobs 1 ) >"$WORK/out" 2>"$WORK/err"
  local rc=$?
  [ $rc = 4 ] || fail "exit $rc on a full registry disk (want 4): $(tail -c 400 "$WORK/err")"
  grep -q "registry" "$WORK/err" || fail "the message does not name the registry: $(cat "$WORK/err")"
  echo "full disk: $(grep -m1 error "$WORK/err")" >&2
  expect_exit 0 $MM registry list --registry "$reg" --key-file "$k" --json
  local done_before; done_before=$(json_field .copies)
  expect_exit 0 $MM batch "$WORK/f/job.json" -q --json
  [ "$(json_field .copies_already_done)" = "$done_before" ] || fail "resume after the full disk: $(cat "$WORK/out")"
  [ "$(json_field '.copies_made + .copies_already_done')" = 60 ] || fail "not 60 copies after the resume"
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

case_key_rotation() {
  # A new key for new copies; copies issued under the old one still trace
  # with both key files; without the old key they are skipped and said so.
  evidence_job "$WORK/e" '["ann"]'
  expect_exit 0 $MM batch "$WORK/e/job.json" -q
  local reg="$WORK/e/out/registry.sqlite" k1="$WORK/e/key.bin" k2="$WORK/e/new.key"
  head -c 32 /dev/urandom >"$k2"
  expect_exit 0 $MM registry rotate --registry "$reg" --key-file "$k1" --new-key-file "$k2" --json
  json_field .head | grep -qE '^[0-9]+:[0-9a-f]{64}$' || fail "rotate: no head"
  expect_exit 3 $MM registry list --registry "$reg" --key-file "$k1"
  expect_exit 0 $MM registry export --registry "$reg" --key-file "$k2"
  [ "$(json_field '.copies[0].key_fingerprint')" != "$(json_field .key_fingerprint)" ] ||
    fail "the old copy does not name its key"
  # New copies under the new key.
  sed -i 's/key.bin/new.key/; s/\["ann"\]/["ann", "ben"]/' "$WORK/e/job.json"
  expect_exit 0 $MM batch "$WORK/e/job.json" -q --json
  [ "$(json_field .copies_made)" = 1 ] && [ "$(json_field .copies_already_done)" = 1 ] || fail "after rotation: $(cat "$WORK/out")"
  expect_exit 0 $MM trace -i "$WORK/e/out/cat/cow.off/ann.off" --registry "$reg" --key-file "$k2" --key-file "$k1" --json
  [ "$(json_field .licensee)" = ann ] || fail "the old key's copy: $(cat "$WORK/out")"
  expect_exit 0 $MM trace -i "$WORK/e/out/cat/cow.off/ben.off" --registry "$reg" --key-file "$k1" --key-file "$k2" --json
  [ "$(json_field .licensee)" = ben ] || fail "the new key's copy: $(cat "$WORK/out")"
  expect_exit 0 $MM trace -i "$WORK/e/out/cat/cow.off/ann.off" --registry "$reg" --key-file "$k2" --json
  [ "$(jq -r .licensee "$WORK/out")" = null ] || fail "read without its key"
  jq -e '.skipped | map(select(test("give that key file too"))) | length == 1' "$WORK/out" >/dev/null ||
    fail "the old key's copies are not said skipped: $(cat "$WORK/out")"
  mkdir -p "$WORK/e/s"; cp "$WORK/e/out/cat/cow.off/ann.off" "$WORK/e/s/a.off"; cp "$WORK/e/out/cat/cow.off/ben.off" "$WORK/e/s/b.off"
  printf '{ "kind": "trace", "inputs": ["s/*"], "out": "t", "registry": "out/registry.sqlite", "key_file": ["new.key", "key.bin"] }' >"$WORK/e/t.json"
  expect_exit 0 $MM batch "$WORK/e/t.json" -q --json
  [ "$(json_field .accused)" = 2 ] || fail "trace job with two keys: $(cat "$WORK/out")"
}

# Dispatch last, once every case is defined; an unknown case is a failure.
declare -F "case_${1:?case name}" >/dev/null || fail "no case '$1'"
"case_$1" && echo "PASS: $1"
