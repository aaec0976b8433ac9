# SPDX-License-Identifier: GPL-3.0-or-later
# meshmark attack.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_attack_list() {
  expect_exit 0 $MM attack --list --json
  jq -e 'map(.name) | index("noise") != null' "$WORK/out" >/dev/null || fail "noise not listed"
  expect_exit 2 $MM attack nosuch:3 -i "$DATA/cow.off" -o "$WORK/a.vtp"
  expect_exit 2 $MM attack noise -i "$DATA/cow.off" -o "$WORK/a.vtp"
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

case_deployment_attacks() {
  # draco:BITS gives the vertices and faces that Debian's draco_encoder -qp
  # BITS and draco_decoder give (the same positions, in another order);
  # meshopt-simplify:PERCENT keeps that share of the triangles and only
  # vertices of the input; both are in --list and in a bench.
  command -v draco_encoder >/dev/null || fail "no draco_encoder (scripts/setup.sh installs draco)"
  expect_exit 0 $MM attack reorder --seed 0 -i "$DATA/cow.off" -o "$WORK/cow.obj" -q
  for bits in 8 11 14; do
    expect_exit 0 $MM attack "draco:$bits" -i "$WORK/cow.obj" -o "$WORK/ours.obj" -q
    draco_encoder -qp "$bits" -i "$WORK/cow.obj" -o "$WORK/c.drc" >/dev/null || fail "draco_encoder"
    draco_decoder -i "$WORK/c.drc" -o "$WORK/theirs.obj" >/dev/null || fail "draco_decoder"
    python3 - "$WORK/ours.obj" "$WORK/theirs.obj" <<'PY' || fail "draco:$bits differs from draco_encoder -qp $bits + draco_decoder"
import collections, math, sys
def read(f):
    v, t = [], []
    for l in open(f):
        if l.startswith('v '):
            v.append(tuple(float(x) for x in l.split()[1:4]))
        elif l.startswith('f '):
            t.append(tuple(int(p.split('/')[0]) - 1 for p in l.split()[1:4]))
    return v, t
(va, ta), (vb, tb) = read(sys.argv[1]), read(sys.argv[2])
# Every vertex of one within 2e-6 of one of the other's (the decoder
# prints 6 decimals), both ways.
def far(a, b):
    grid = collections.defaultdict(list)
    for p in b:
        grid[tuple(math.floor(x * 1e4) for x in p)].append(p)
    worst = 0
    for p in a:
        k = tuple(math.floor(x * 1e4) for x in p)
        near = [q for d in range(27) for q in grid.get((k[0] + d // 9 - 1, k[1] + d // 3 % 3 - 1, k[2] + d % 3 - 1), [])]
        worst = max(worst, min((math.dist(p, q) for q in near), default=1))
    return worst
# The faces as triangles of positions, in their cyclic order.
def tris(v, t):
    out = collections.Counter()
    for f in t:
        c = [tuple(round(x * 2e5) for x in v[i]) for i in f]
        k = c.index(min(c))
        out[tuple(c[k:] + c[:k])] += 1
    return out
missing = sum((tris(va, ta) - tris(vb, tb)).values())
print(f"vertices {len(va)} / {len(vb)}, faces {len(ta)} / {len(tb)}, apart {far(va, vb):.2g} / {far(vb, va):.2g}, faces unmatched {missing}")
sys.exit(0 if len(va) == len(vb) and len(ta) == len(tb) and far(va, vb) < 2e-6 and far(vb, va) < 2e-6 and missing <= len(ta) // 100 else 1)
PY
  done
  expect_exit 2 $MM attack draco:7 -i "$WORK/cow.obj" -o "$WORK/x.obj"
  expect_exit 0 $MM attack meshopt-simplify:30 -i "$DATA/cow.off" -o "$WORK/s.off" -q
  local f; f=$(sed -n 2p "$WORK/s.off" | awk '{print $2}')
  [ "$f" -ge 1700 ] && [ "$f" -le 1780 ] || fail "meshopt-simplify:30 kept $f of 5804 faces"
  expect_exit 0 $MM attack --list --json
  jq -e '[.[].name] | index("draco") and index("meshopt-simplify")' "$WORK/out" >/dev/null ||
    fail "not in --list: $(cat "$WORK/out")"
  # The mesh named with its folder, as the deployment run names the unseen
  # sets' meshes: its plots are named flat (the run once ended in exit 4,
  # "plots/unseen/lion-head.off_draco.dat: cannot write").
  cat >"$WORK/dep.json" <<JSON
{ "name": "deployment", "trials": 1, "samples": 2000, "mesh_dir": "$(dirname "$DATA")", "meshes": ["$(basename "$DATA")/cow.off"],
  "methods": ["cho-mean"], "attacks": [{ "name": "draco", "levels": [11] }, { "name": "meshopt-simplify", "levels": [90] }],
  "operating_points": [ { "name": "geometric", "metric": "mrms", "target": 0.02 } ] }
JSON
  expect_exit 0 $MM bench "$WORK/dep.json" --out "$WORK/dep" -q
  jq -e '[.cells[0].attacks[] | select(.attack == "draco" or .attack == "meshopt-simplify") | .ber] | length == 2' \
    "$WORK/dep/results.json" >/dev/null || fail "bench: $(jq -c '.cells[0].attacks' "$WORK/dep/results.json")"
  [ -f "$WORK/dep/plots/$(basename "$DATA")_cow.off_geometric_distortion.dat" ] || fail "plots: $(ls "$WORK/dep/plots" | head -3)"
}
