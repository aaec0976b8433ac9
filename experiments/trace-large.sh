#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# A trace job over 1,000 real suspects against a registry of 10^4 models x
# 100 licensees (issue: catalogue scale, deliverable 2). The real part: the
# nine models of the fourth unseen set (data/fetch.sh --unseen4) marked with
# surface-private (64 bits, MRMS 0.02 %) for licensees l0..l9; the rest of the
# registry synthetic (perf/synthetic_registry.cpp --records: each model a
# real one stretched in a random frame by factors in [0.5, 1.5), with its
# shape descriptor and a record carrying its registration reference, 100
# licensees' copies each). The
# suspects: copies of the real models, each cropped by 30 %, noised (0.1 %)
# and moved, simplified to 50 %, or quantized to 10 bits and moved.
# Usage: experiments/trace-large.sh [OUT] (default experiments/results/trace-large)
# SETS: the fetched sets the real models come from (default unseen4; the
# ranking's tolerances were set on it, so a check uses others, e.g.
# SETS="unseen unseen2").
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
OUT=${1:-experiments/results/trace-large}
MM=${MM:-$ROOT/build/bin/meshmark}
SYN=${SYN:-$ROOT/build/bin/synthetic_registry}
SUSPECTS=${SUSPECTS:-1000}
MODELS=${MODELS:-9991}
WORK=${WORK:-/tmp/trace-large}
SETS=${SETS:-unseen4}
for set in $SETS; do bash data/fetch.sh --$set >/dev/null; done
mkdir -p "$OUT"
# REUSE=1: keep WORK's registry and suspects (an interrupted run goes on).
if [ -z "${REUSE:-}" ] || [ ! -f "$WORK/grow_s" ]; then
rm -rf "$WORK"
mkdir -p "$WORK/cat" "$WORK/suspects"
for set in $SETS; do cp data/cache/$set/* "$WORK/cat/"; done
printf 'trace-large experiment key' >"$WORK/key.bin"
cat >"$WORK/embed.json" <<JSON
{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin",
  "licensees": ["l0", "l1", "l2", "l3", "l4", "l5", "l6", "l7", "l8", "l9"],
  "method": "surface-private", "target_mrms": 0.02, "options": { "bits": 64 } }
JSON
$MM batch "$WORK/embed.json" -q --jobs 2
start=$(date +%s)
$SYN "$WORK/out/registry.sqlite" "$WORK/key.bin" "$MODELS" 100 --records "$WORK" >"$WORK/head.txt"
echo $(($(date +%s) - start)) >"$WORK/grow_s"
fi
grow_s=$(cat "$WORK/grow_s")
mapfile -t mlist < <(cd "$WORK/cat" && ls)
attacks=("crop:30" "noise:0.1 similarity" "simplify:50" "quantize:10 similarity")
for ((t = 0; t < SUSPECTS; ++t)); do
  m=${mlist[$((t % ${#mlist[@]}))]}
  l=l$(((t / ${#mlist[@]}) % 10))
  a=${attacks[$((t / 3 % 4))]}
  s="$WORK/suspects/$t-$m-$l-${a%%[: ]*}.ply"
  [ -f "$s" ] && continue
  # shellcheck disable=SC2086
  $MM attack $a --seed $((t + 1)) -i "$WORK/out/cat/$m/$l.${m##*.}" -o "$s" -q
done
cat >"$WORK/trace.json" <<JSON
{ "kind": "trace", "inputs": ["suspects/*"], "out": "trace", "registry": "out/registry.sqlite",
  "key_file": "key.bin" }
JSON
start=$(date +%s.%N)
$MM batch "$WORK/trace.json" -q --jobs 2 || true
trace_s=$(echo "$(date +%s.%N) - $start" | bc -l)
jq -c '.suspects[] | {suspect, ok, licensee, model, hypotheses, error: (.error // "" | .[0:200])}' "$WORK/trace/trace-report.json" >"$OUT/suspects.jsonl"
python3 - "$WORK" "$OUT" "$trace_s" "$grow_s" "$SUSPECTS" "$SETS" <<'PY'
import collections, json, re, sqlite3, sys
work, out, trace_s, grow_s, n, sets = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4], int(sys.argv[5]), sys.argv[6]
rep = json.load(open(work + "/trace/trace-report.json"))
db = sqlite3.connect(work + "/out/registry.sqlite")
models = db.execute("select count(*) from models").fetchone()[0]
copies = db.execute("select count(*) from copies").fetchone()[0]
lic = db.execute("select count(*) from licensees").fetchone()[0]
real = db.execute("select count(*) from models where name not like 'synthetic/%'").fetchone()[0]
by = collections.defaultdict(lambda: [0, 0, 0, 0])
for r in rep["suspects"]:
    m = re.match(r"suspects/(\d+)-(.+)-(l\d+)-([a-z]+)\.ply$", r["suspect"]); t, model, licensee, attack = m.groups()
    row = by[attack]; row[0] += 1
    if not r.get("ok", False): row[3] += 1; continue
    acc = r.get("licensee")
    if acc == licensee: row[1] += 1
    elif acc is not None: row[2] += 1
lines = ["# A trace job over %d suspects against %d models x %d licensees (%d copies)" % (n, models, lic, copies), "",
    "`SETS=\"%s\" bash experiments/trace-large.sh`: %d real models (data/cache/ of %s; surface-private, 64 bits, MRMS 0.02 %%, licensees l0..l9), the rest synthetic (perf/synthetic_registry.cpp --records: real models stretched in a random frame, with their records; adding them: %s s); one trace job, 2 workers." % (sets, real, sets, grow_s), "",
    "Wall time of the trace job: %.0f s (%.2f s per suspect per worker), opening and verifying the registry included." % (trace_s, 2 * trace_s / n), "",
    "| attack | suspects | traced to their licensee | another licensee accused | failed |", "|---|---|---|---|---|"]
for a in sorted(by):
    s = by[a]; lines.append("| %s | %d | %d | %d | %d |" % (a, s[0], s[1], s[2], s[3]))
open(out + "/README.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
