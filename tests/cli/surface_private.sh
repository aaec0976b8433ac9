# SPDX-License-Identifier: GPL-3.0-or-later
# The surface-private method through the command (filters/surface_private).
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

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
