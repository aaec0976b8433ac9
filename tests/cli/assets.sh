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
  # In batch, a companion's folder beside the copy that links out of the
  # output folder: the task fails and leaves nothing, neither the copy nor
  # any companion, inside or outside.
  mkdir -p "$WORK/b/cat" "$WORK/b/away"
  make_textured_obj "$DATA/camel.off" "$WORK/b/cat/m"
  head -c 32 /dev/urandom >"$WORK/b/key.bin"
  mkdir -p "$WORK/b/out/cat/m/part.obj"
  ln -s "$WORK/b/away" "$WORK/b/out/cat/m/part.obj/tex"
  printf '{ "kind": "embed", "inputs": ["cat/m/*.obj"], "out": "out", "key_file": "key.bin", "licensees": ["ann"], "method": "cho-mean" }' >"$WORK/b/j.json"
  expect_exit 5 $MM batch "$WORK/b/j.json" -q
  grep -q "outside the output folder" "$WORK/err" || fail "no reason: $(cat "$WORK/err")"
  [ -z "$(ls -A "$WORK/b/away")" ] || fail "written through the link: $(ls "$WORK/b/away")"
  [ "$(ls -A "$WORK/b/out/cat/m/part.obj")" = tex ] || fail "left behind: $(ls "$WORK/b/out/cat/m/part.obj")"
}

# Whether the independent glTF readers are at hand (data/fetch.sh fetches
# the validator; setup installs node and assimp).
gltf_validate() { node "$here/../../scripts/gltf-validate.js" "$1" "$(dirname "$DATA")/tools/gltf-validator" >"$WORK/validator" || fail "the glTF validator on $1: $(cat "$WORK/validator")"; }
asset_diff() { python3 "$here/../../scripts/asset-diff.py" "$1" "$2" >"$WORK/diff" || fail "$2 differs from $1 outside the mark: $(cat "$WORK/diff")"; }

case_gltf_assets_keep_the_scene() {
  # Two assets of two fetched meshes (a node hierarchy with rotations,
  # scales and a matrix, an instanced mesh, interleaved positions and
  # normals, two primitives sharing one accessor, a textured PBR material,
  # a camera, an animation, extras, an extension), as .glb and as .gltf
  # with an external buffer and image, marked in batch for two licensees:
  # each copy is the same asset but for positions and normals (the
  # structural diff, the Khronos validator), its image beside it, and is
  # traced to its licensee, also once flattened into one PLY by assimp.
  command -v assimp >/dev/null || fail "no assimp (setup installs assimp-utils)"
  mkdir -p "$WORK/job/cat/scene"
  python3 "$here/make_gltf.py" "$DATA/fandisk.off" "$DATA/mushroom.off" "$WORK/job/cat/asset.glb" || fail "asset.glb"
  python3 "$here/make_gltf.py" "$DATA/camel.off" "$DATA/elephant.off" "$WORK/job/cat/scene/scene.gltf" || fail "scene.gltf"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*.glb", "cat/scene/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann", "ben"], "method": "surface-private" }' >"$WORK/job/j.json"
  expect_exit 0 $MM batch "$WORK/job/j.json" -q --json
  [ "$(json_field .copies_made)" = 4 ] || fail "not 4 copies: $(cat "$WORK/out")"
  local R=(--registry "$WORK/job/out/registry.sqlite" --key-file "$WORK/job/key.bin")
  for who in ann ben; do
    local glb="$WORK/job/out/cat/asset.glb/$who.glb" gltf="$WORK/job/out/cat/scene/scene.gltf/$who.gltf"
    asset_diff "$WORK/job/cat/asset.glb" "$glb"
    asset_diff "$WORK/job/cat/scene/scene.gltf" "$gltf"
    grep -q "\"uri\": \"$who.bin\"" "$gltf" || fail "the rewritten buffer is not named after the copy"
    cmp "$WORK/job/cat/scene/tex.png" "$(dirname "$gltf")/tex.png" || fail "the image is not beside the copy"
    gltf_validate "$glb"
    gltf_validate "$gltf"
    for f in "$glb" "$gltf"; do
      expect_exit 0 $MM trace -i "$f" "${R[@]}" --json
      [ "$(json_field .licensee)" = $who ] || fail "$f traced to $(jq -r .licensee "$WORK/out")"
    done
    assimp export "$glb" "$WORK/flat-$who.ply" >/dev/null 2>&1 || fail "assimp export"
    expect_exit 0 $MM trace -i "$WORK/flat-$who.ply" "${R[@]}" --json
    [ "$(json_field .licensee)" = $who ] || fail "the flattened copy traced to $(jq -r .licensee "$WORK/out")"
  done
  expect_exit 0 $MM trace -i "$WORK/job/cat/asset.glb" "${R[@]}" --json
  [ "$(jq -r .licensee "$WORK/out")" = null ] || fail "the original accuses someone"
  # A trace job over a folder of suspects: a .glb, and a .gltf with its
  # buffer and image beside it (not models: left out).
  mkdir -p "$WORK/job/suspects"
  cp "$WORK/job/out/cat/asset.glb/ben.glb" "$WORK/job/suspects/found.glb"
  cp "$WORK/job/out/cat/scene/scene.gltf/ann.gltf" "$WORK/job/out/cat/scene/scene.gltf/ann.bin" \
    "$WORK/job/out/cat/scene/scene.gltf/tex.png" "$WORK/job/suspects/"
  printf '{ "kind": "trace", "inputs": ["suspects/*"], "out": "traced", "registry": "out/registry.sqlite", "key_file": "key.bin" }' >"$WORK/job/t.json"
  expect_exit 0 $MM batch "$WORK/job/t.json" -q
  [ "$(jq -r '[.suspects[] | "\(.suspect | split("/") | last)=\(.licensee)"] | sort | join(" ")' "$WORK/job/traced/trace-report.json")" = "ann.gltf=ann found.glb=ben" ] ||
    fail "the trace job: $(jq -c '[.suspects[] | {suspect, licensee}]' "$WORK/job/traced/trace-report.json")"
}

case_gltf_real_assets() {
  # assimp-testmodels' 2CylinderEngine (29 meshes, 14 instanced by several
  # nodes): its copy is the same asset, valid, and reads back; so is the
  # copy of its Draco-compressed version.
  [ -f "$ASSETS/.complete" ] || fail "no assets in $ASSETS (data/fetch.sh fetches them)"
  local in="$ASSETS/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"
  printf 'engine key' >"$WORK/key"
  expect_exit 0 $MM embed --method surface-private --merge-points --key-file "$WORK/key" --record "$WORK/r.json" \
    --message engine -i "$in" -o "$WORK/engine.glb" --json -q
  [ "$(json_field .keep_structure)" = true ] || fail "not kept"
  asset_diff "$in" "$WORK/engine.glb"
  gltf_validate "$WORK/engine.glb"
  expect_exit 0 $MM extract --method surface-private --key-file "$WORK/key" --record "$WORK/r.json" --bits 64 \
    --expect-message engine -i "$WORK/engine.glb" --json -q
  [ "$(json_field .detected)" = true ] || fail "not detected: $(cat "$WORK/out")"
  local draco="$ASSETS/glTF2/draco/2CylinderEngine.gltf"
  expect_exit 0 $MM info -i "$draco" --json
  [ "$(json_field .as_read.vertices)" -gt 80000 ] || fail "the Draco asset read $(json_field .as_read.vertices) vertices"
  # Its copy as glTF is written decompressed: the Draco data decoded into
  # plain accessors (in copy.bin), the extension gone, the original buffer
  # (which still holds the compressed bufferViews) beside it; valid, read.
  mkdir -p "$WORK/d"
  expect_exit 0 $MM embed --method surface-private --merge-points --key-file "$WORK/key" --record "$WORK/rd.json" \
    --message engine -i "$draco" -o "$WORK/d/copy.gltf" --json -q
  [ "$(jq -r '[.companions[].name] | join(" ")' "$WORK/out")" = 2CylinderEngine.bin ] || fail "companions: $(jq -c .companions "$WORK/out")"
  [ "$(jq -r '.extensionsRequired // [] | length' "$WORK/d/copy.gltf")" = 0 ] || fail "the copy still requires Draco"
  [ "$(jq -c '[.materials, .nodes, .scenes]' "$WORK/d/copy.gltf")" = "$(jq -c '[.materials, .nodes, .scenes]' "$draco")" ] ||
    fail "materials, nodes or scenes changed"
  gltf_validate "$WORK/d/copy.gltf"
  expect_exit 0 $MM extract --method surface-private --key-file "$WORK/key" --record "$WORK/rd.json" --bits 64 \
    --expect-message engine -i "$WORK/d/copy.gltf" --json -q
  [ "$(json_field .detected)" = true ] || fail "the Draco asset's copy: $(cat "$WORK/out")"
}

case_3mf_assets_keep_the_build() {
  # A 3MF model of two fetched meshes (names, part numbers, base materials
  # per triangle, a components object placing one mesh twice, three build
  # items with transforms, metadata), marked in batch for two licensees:
  # each copy is the same model but for vertex positions (the structural
  # diff: numbers within lib3mf's six significant digits), and is traced
  # to its licensee; box.3mf (assimp-testmodels) reads.
  mkdir -p "$WORK/job/cat"
  python3 "$here/make_3mf.py" "$DATA/man.off" "$DATA/mushroom.off" "$WORK/job/cat/parts.3mf" || fail "parts.3mf"
  head -c 32 /dev/urandom >"$WORK/job/key.bin"
  printf '{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin", "licensees": ["ann", "ben"], "method": "surface-private" }' >"$WORK/job/j.json"
  expect_exit 0 $MM batch "$WORK/job/j.json" -q --json
  [ "$(json_field .copies_made)" = 2 ] || fail "not 2 copies: $(cat "$WORK/out")"
  local R=(--registry "$WORK/job/out/registry.sqlite" --key-file "$WORK/job/key.bin")
  for who in ann ben; do
    local copy="$WORK/job/out/cat/parts.3mf/$who.3mf"
    asset_diff "$WORK/job/cat/parts.3mf" "$copy"
    expect_exit 0 $MM trace -i "$copy" "${R[@]}" --json
    [ "$(json_field .licensee)" = $who ] || fail "$who's copy traced to $(jq -r .licensee "$WORK/out")"
  done
  # An independent reader: assimp, once the production extension's UUIDs
  # lib3mf writes are taken out (assimp 5.2.5 fails on any p:UUID; the
  # original has none), flattens ann's copy into a PLY traced to ann.
  python3 - "$WORK/job/out/cat/parts.3mf/ann.3mf" "$WORK/nouuid.3mf" <<'PY' || fail "strip UUIDs"
import re, sys, zipfile
src = zipfile.ZipFile(sys.argv[1])
with zipfile.ZipFile(sys.argv[2], 'w', zipfile.ZIP_DEFLATED) as z:
    for n in src.namelist():
        data = src.read(n)
        z.writestr(n, re.sub(rb' p:UUID="[^"]*"', b'', data) if n.endswith('.model') else data)
PY
  assimp export "$WORK/nouuid.3mf" "$WORK/flat.ply" >/dev/null 2>&1 || fail "assimp export"
  expect_exit 0 $MM trace -i "$WORK/flat.ply" "${R[@]}" --json
  [ "$(json_field .licensee)" = ann ] || fail "assimp's flattened copy traced to $(jq -r .licensee "$WORK/out")"
  expect_exit 0 $MM trace -i "$WORK/job/cat/parts.3mf" "${R[@]}" --json
  [ "$(jq -r .licensee "$WORK/out")" = null ] || fail "the original accuses someone"
  # The same input gives the same bytes (lib3mf's made-up UUIDs derived).
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$WORK/job/cat/parts.3mf" -o "$WORK/a.3mf" -q
  expect_exit 0 $MM embed --method cho-mean --key-file "$WORK/job/key.bin" --payload 0123456789abcdef \
    -i "$WORK/job/cat/parts.3mf" -o "$WORK/b.3mf" -q
  cmp "$WORK/a.3mf" "$WORK/b.3mf" || fail "two runs gave two files"
  [ -f "$ASSETS/.complete" ] || fail "no assets in $ASSETS (data/fetch.sh fetches them)"
  expect_exit 0 $MM info -i "$ASSETS/3MF/box.3mf" --json
  [ "$(json_field .as_read.vertices)" = 8 ] || fail "box.3mf: $(json_field .as_read.vertices) vertices"
  printf 'not a zip' >"$WORK/bad.3mf"
  expect_exit 3 $MM info -i "$WORK/bad.3mf"
}

case_drc_files_read_and_written() {
  # Draco files: written with positions not quantized (Debian's
  # draco_decoder reads them back to the float32 positions), read, and a
  # .drc copy of a .drc model reads its mark back.
  expect_exit 0 $MM attack reorder --seed 0 -i "$DATA/camel.off" -o "$WORK/camel.drc" -q
  draco_decoder -i "$WORK/camel.drc" -o "$WORK/theirs.ply" >/dev/null || fail "draco_decoder"
  expect_exit 0 $MM compare "$DATA/camel.off" "$WORK/theirs.ply" --json
  [ "$(jq '.mrms_percent < 1e-5' "$WORK/out")" = true ] || fail "draco_decoder reads other positions: $(cat "$WORK/out")"
  printf 'drc key' >"$WORK/key"
  expect_exit 0 $MM embed --method surface-private --key-file "$WORK/key" --record "$WORK/r.json" --message drc \
    -i "$WORK/camel.drc" -o "$WORK/copy.drc" -q
  expect_exit 0 $MM extract --method surface-private --key-file "$WORK/key" --record "$WORK/r.json" --bits 64 \
    --expect-message drc -i "$WORK/copy.drc" --json -q
  [ "$(json_field .ber)" = 0 ] || fail "the .drc copy reads $(json_field .ber)"
  head -c 100 "$WORK/camel.drc" >"$WORK/cut.drc"
  expect_exit 3 $MM info -i "$WORK/cut.drc"
}
