# SPDX-License-Identifier: GPL-3.0-or-later
# The registry is evidence: meshmark registry, downgrades, tampering, the schema,
# rollbacks, a full disk, key rotation.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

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
