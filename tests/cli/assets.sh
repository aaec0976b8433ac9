# SPDX-License-Identifier: GPL-3.0-or-later
# Real assets (docs/assets.md): copies that differ from their original only
# where the mark is, companions beside them, hostile names refused.
ASSETS="$(dirname "$DATA")/assets"

# Every line of two OBJ files but the v and vn lines, in order.
obj_structure() { grep -v -e '^v ' -e '^vn ' "$1"; }

case_obj_assets_keep_every_line() {
  # The spider (assimp-testmodels): mtllib, five materials, 19 groups, vt and
  # vn indexed apart from v, Windows texture names (".\SpiderTex.jpg").
  [ -f "$ASSETS/.complete" ] || fail "no assets in $ASSETS (data/fetch.sh fetches them)"
  mkdir -p "$WORK/job/cat"
  cp "$ASSETS"/OBJ/* "$WORK/job/cat/"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann", "ben"], "method": "surface-private", "options": { "bits": 32 } }' >"$WORK/job/j.json"
  expect_exit 0 $MM batch "$WORK/job/j.json" -q --json
  [ "$(json_field .copies_made)" = 2 ] || fail "not 2 copies: $(cat "$WORK/out")"
  [ "$(jq '.not_models | length' "$WORK/out")" = 6 ] || fail "the .mtl and textures were not left out: $(jq -c .not_models "$WORK/out")"
  local in="$WORK/job/cat/spider.obj" dir="$WORK/job/out/cat/spider.obj"
  for who in ann ben; do
    cmp <(obj_structure "$in") <(obj_structure "$dir/$who.obj") || fail "$who: a line other than v or vn changed"
    [ "$(grep -c '^v ' "$dir/$who.obj")" = "$(grep -c '^v ' "$in")" ] || fail "$who: v lines"
    [ "$(grep -c '^vn ' "$dir/$who.obj")" = "$(grep -c '^vn ' "$in")" ] || fail "$who: vn lines"
  done
  # The library and the five textures it names, byte for byte.
  for f in spider.mtl SpiderTex.jpg drkwood2.jpg wal67ar_small.jpg wal69ar_small.jpg engineflare1.jpg; do
    cmp "$WORK/job/cat/$f" "$dir/$f" || fail "$f not beside the copies"
  done
  # Normals turned with the surface: their lengths kept (the spider has a
  # zero one), most of them moved, none far.
  paste -d' ' <(grep '^vn ' "$in") <(grep '^vn ' "$dir/ann.obj") |
    awk '{ l = sqrt($6^2 + $7^2 + $8^2) - sqrt($2^2 + $3^2 + $4^2); if (l < -0.001 || l > 0.001) bad++; d = ($2-$6)^2 + ($3-$7)^2 + ($4-$8)^2; if (d > 1e-12) moved++; if (d > 0.25) far++ }
      END { exit !(bad == 0 && moved > NR / 2 && far == 0) }' || fail "the normals did not turn with the surface"
  # (The spider, 762 vertices in 19 parts, is too small to read 32 bits
  # reliably: the private mark's limits are their own issue. Tracing is
  # shown on the part below.)
  # meshmark embed, unasked: the same kind of copy, its companions beside it.
  mkdir -p "$WORK/e"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$in" -o "$WORK/e/copy.obj" --json -q
  [ "$(json_field .keep_structure)" = true ] || fail "embed OBJ to OBJ did not keep the structure"
  [ "$(jq '[.companions[] | select(.status == "copied")] | length' "$WORK/out")" = 6 ] || fail "companions: $(jq -c .companions "$WORK/out")"
  cmp <(obj_structure "$in") <(obj_structure "$WORK/e/copy.obj") || fail "embed: a line other than v or vn changed"
  cmp "$WORK/job/cat/SpiderTex.jpg" "$WORK/e/SpiderTex.jpg" || fail "embed: texture not beside the copy"
  # A second copy in the same folder finds them in place; a different file
  # of a companion's name is never replaced (a warning says so).
  printf 'not the library' >"$WORK/e/spider.mtl"
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$in" -o "$WORK/e/copy2.obj" --json -q
  [ "$(cat "$WORK/e/spider.mtl")" = "not the library" ] || fail "a different spider.mtl was replaced"
  grep -q "spider.mtl.*not replaced" "$WORK/err" || fail "no warning: $(cat "$WORK/err")"
}

case_obj_textured_part_traced() {
  # fandisk made a textured asset (two materials, a texture seam, groups,
  # normals indexed apart, textures in a subfolder): marked in batch for
  # three licensees, each copy keeps every line but v and vn, gets the
  # library and textures beside it, and is traced to its licensee, also
  # after noise and after being converted to PLY by another route.
  mkdir -p "$WORK/job"
  make_textured_obj "$DATA/fandisk.off" "$WORK/job/cat"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann", "ben", "cy"], "method": "surface-private" }' >"$WORK/job/j.json"
  expect_exit 0 $MM batch "$WORK/job/j.json" -q --json
  [ "$(json_field .copies_made)" = 3 ] || fail "not 3 copies: $(cat "$WORK/out")"
  local in="$WORK/job/cat/part.obj" dir="$WORK/job/out/cat/part.obj"
  for who in ann ben cy; do
    cmp <(obj_structure "$in") <(obj_structure "$dir/$who.obj") || fail "$who: a line other than v or vn changed"
  done
  cmp "$WORK/job/cat/part.mtl" "$dir/part.mtl" && cmp "$WORK/job/cat/tex/b.png" "$dir/tex/b.png" ||
    fail "the library or a texture is not beside the copies"
  local R=(--registry "$WORK/job/out/registry.sqlite" --key-file "$WORK/job/key.bin")
  expect_exit 0 $MM trace -i "$dir/cy.obj" "${R[@]}" --json
  [ "$(json_field .licensee)" = cy ] || fail "cy's copy traced to $(jq -r .licensee "$WORK/out")"
  expect_exit 0 $MM attack noise:0.05 --seed 3 -i "$dir/ann.obj" -o "$WORK/s.ply" -q
  expect_exit 0 $MM trace -i "$WORK/s.ply" "${R[@]}" --json
  [ "$(json_field .licensee)" = ann ] || fail "ann's noised PLY traced to $(jq -r .licensee "$WORK/out")"
  expect_exit 0 $MM trace -i "$in" "${R[@]}" --json
  [ "$(jq -r .licensee "$WORK/out")" = null ] || fail "the original accuses someone"
}

case_obj_companions_stay_inside() {
  # Names in a hostile OBJ and its library: absolute, "..", a drive letter,
  # a link out of the folder, a device: none is read or copied.
  mkdir -p "$WORK/m" "$WORK/outside" "$WORK/c"
  printf 'secret' >"$WORK/outside/secret.png"
  ln -s "$WORK/outside/secret.png" "$WORK/m/link.png"
  ln -s /dev/zero "$WORK/m/zero.png"
  printf 'newmtl a\nmap_Kd ../outside/secret.png\nmap_Ks /etc/passwd\nmap_Ka C:\\x.png\nmap_d link.png\nbump zero.png\nmap_Bump ok.png\n' >"$WORK/m/lib.mtl"
  printf 'fine' >"$WORK/m/ok.png"
  { printf 'mtllib lib.mtl ../outside/x.mtl /etc/hostname\nusemtl a\n'; awk 'BEGIN { for (i = 0; i < 30; i++) for (j = 0; j < 30; j++) printf "v %d %d %f\n", i, j, sin(i) * cos(j);
    for (i = 0; i < 29; i++) for (j = 0; j < 29; j++) { a = i * 30 + j + 1; printf "f %d %d %d\nf %d %d %d\n", a, a + 30, a + 1, a + 1, a + 30, a + 31 } }'; } >"$WORK/m/h.obj"
  expect_exit 0 $MM embed --method cho-mean --key "k" --payload 0123456789abcdef -i "$WORK/m/h.obj" -o "$WORK/c/h.obj" --json -q
  [ "$(jq -c '[.companions[] | select(.status == "copied") | .name]' "$WORK/out")" = '["lib.mtl","ok.png"]' ] ||
    fail "copied: $(jq -c .companions "$WORK/out")"
  [ "$(ls "$WORK/c" | sort | tr '\n' ' ')" = "h.obj lib.mtl ok.png " ] || fail "written: $(ls "$WORK/c")"
  [ "$(jq '[.companions[] | select(.problem)] | length' "$WORK/out")" = 7 ] || fail "refused: $(jq -c .companions "$WORK/out")"
}
