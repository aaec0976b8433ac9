# SPDX-License-Identifier: GPL-3.0-or-later
# What every command-line case shares (sourced by tests/cli/cli.sh): the
# environment, a work folder removed on exit, a key file, and the checks
# the cases make (exit codes, JSON fields, no key in any message), with the
# small catalogues several cases build.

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

# png_size FILE: "WIDTHxHEIGHT" from the PNG header, or fails.
png_size() {
  [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$1 is not a PNG"
  local w h
  w=$(od -An -tu1 -j16 -N4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
  h=$(od -An -tu1 -j20 -N4 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4 }')
  echo "${w}x${h}"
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

# A bumpy sphere of quads (triangles at the poles) with texture
# coordinates and rough radial normals, as an OBJ: 4,514 vertices, 4,608 faces.
# make_textured_obj OFF DIR: DIR/part.obj made of the OFF mesh as a textured
# asset: mtllib, two materials (x < mean x, and the rest), groups, texture
# coordinates by planar projection with a seam where the materials meet
# (a vertex there has two), smooth normals indexed apart; DIR/part.mtl
# naming DIR/tex/a.png and DIR/tex/b.png (a few bytes each).
make_textured_obj() {
  mkdir -p "$2/tex"
  printf 'newmtl a\nKd 0.8 0.2 0.2\nmap_Kd tex/a.png\nnewmtl b\nKd 0.2 0.2 0.8\nmap_Kd -s 2 2 1 tex/b.png\n' >"$2/part.mtl"
  printf 'not really a PNG: a' >"$2/tex/a.png"
  printf 'not really a PNG: b' >"$2/tex/b.png"
  # (n and f start at 0: an unset awk variable indexes an array as "".)
  awk 'BEGIN { n = 0; f = 0; line = 0 }
    NF == 0 || $1 ~ /^#/ { next }
    ++line == 1 { next } line == 2 { nv = $1; nf = $2; next }
    n < nv { x[n] = $1; y[n] = $2; z[n] = $3; sx += $1; n++; next }
    f < nf { a[f] = $2; b[f] = $3; c[f] = $4; f++ }
    END {
      mx = sx / nv
      print "# a textured part\nmtllib part.mtl\no part"
      for (i = 0; i < nv; i++) printf "v %.9g %.9g %.9g\n", x[i], y[i], z[i]
      for (i = 0; i < nv; i++) printf "vt %.6f %.6f\n", x[i], y[i]
      for (i = 0; i < nv; i++) printf "vt %.6f %.6f\n", y[i], z[i]
      for (i = 0; i < nf; i++) {
        ux = x[b[i]] - x[a[i]]; uy = y[b[i]] - y[a[i]]; uz = z[b[i]] - z[a[i]]
        wx = x[c[i]] - x[a[i]]; wy = y[c[i]] - y[a[i]]; wz = z[c[i]] - z[a[i]]
        nx = uy * wz - uz * wy; ny = uz * wx - ux * wz; nz = ux * wy - uy * wx
        for (k = 0; k < 3; k++) { v = k == 0 ? a[i] : k == 1 ? b[i] : c[i]; Nx[v] += nx; Ny[v] += ny; Nz[v] += nz }
      }
      for (i = 0; i < nv; i++) { l = sqrt(Nx[i]^2 + Ny[i]^2 + Nz[i]^2); if (l == 0) l = 1; printf "vn %.6f %.6f %.6f\n", Nx[i] / l, Ny[i] / l, Nz[i] / l }
      for (m = 0; m < 2; m++) {
        printf "g side%d\nusemtl %s\ns 1\n", m, m ? "b" : "a"
        for (i = 0; i < nf; i++) {
          side = (x[a[i]] + x[b[i]] + x[c[i]]) / 3 < mx ? 0 : 1
          if (side != m) continue
          t = m * nv + 1
          printf "f %d/%d/%d %d/%d/%d %d/%d/%d\n", a[i] + 1, a[i] + t, a[i] + 1, b[i] + 1, b[i] + t, b[i] + 1, c[i] + 1, c[i] + t, c[i] + 1
        }
      }
    }' "$1" >"$2/part.obj"
}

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
