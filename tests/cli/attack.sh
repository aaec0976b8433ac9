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
