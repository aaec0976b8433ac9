# SPDX-License-Identifier: GPL-3.0-or-later
# meshmark bench, null-trials and trace-trials.
# Cases of tests/cli/cli.sh (one function case_<name> each; lib.sh's helpers).

case_bench_quick() {
  local cfg="$SRC/../experiments/quick.json"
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
  python3 "$SRC/../experiments/robustness-analysis.py" "$WORK/r.json" --new new >"$WORK/a.md" 2>"$WORK/err" ||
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
  python3 "$SRC/../experiments/robustness-analysis.py" "$WORK/e.json" --new new >"$WORK/e.md" 2>"$WORK/err" ||
    fail "ecc analysis failed: $(cat "$WORK/err")"
  # new: 3 cells x 5 readings, all at BER <= 0.05, one not decoded.
  grep -q "^| new | geometric | 15 | 15 | 14 | 1 | 14 |" "$WORK/e.md" ||
    fail "ecc row of new: $(grep '^| new' "$WORK/e.md")"
  grep -q "^| old-a | geometric | 15 | 3 | 3 | 0 | 3 |" "$WORK/e.md" ||
    fail "ecc row of old-a: $(grep '^| old-a' "$WORK/e.md")"
  grep -q "^- new_t0: noise:0.1, raw BER 0.040" "$WORK/e.md" || fail "the miss is not named: $(cat "$WORK/e.md")"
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
