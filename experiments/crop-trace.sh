#!/bin/bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Cropped copies traced (issue: catalogue scale, deliverable 2), on the
# fourth unseen set (data/fetch.sh --unseen4, DATA.md): nine models, five
# licensees each, surface-private at 64 bits calibrated to MRMS 0.02 %; then
# TRIALS cropped copies (crop:30, a random plane removes 30 % of the
# vertices; licensee and seed drawn per trial) and NOBODY crops of the
# unmarked originals, all traced by one trace job against the registry.
# Counted: crops traced to their licensee, crops accusing anyone else, and
# the report's `model` against the model cropped.
# Usage: experiments/crop-trace.sh [OUT] (default experiments/results/crop-trace)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
OUT=${1:-experiments/results/crop-trace}
MM=${MM:-$ROOT/build/bin/meshmark}
TRIALS=${TRIALS:-240}
NOBODY=${NOBODY:-40}
WORK=${WORK:-/tmp/crop-trace}
if [ -z "${REPORT_ONLY:-}" ]; then
bash data/fetch.sh --unseen4 >/dev/null
rm -rf "$WORK"
mkdir -p "$WORK/cat" "$WORK/suspects" "$OUT"
cp data/cache/unseen4/* "$WORK/cat/"
printf 'crop-trace experiment key' >"$WORK/key.bin"
models=$(cd "$WORK/cat" && ls)
licensees='"ann", "ben", "cid", "dan", "eve"'
cat >"$WORK/embed.json" <<JSON
{ "kind": "embed", "inputs": ["cat/*"], "out": "out", "key_file": "key.bin",
  "licensees": [$licensees], "method": "surface-private", "target_mrms": 0.02,
  "options": { "bits": 64 } }
JSON
start=$(date +%s)
$MM batch "$WORK/embed.json" -q --jobs 2
embed_s=$(($(date +%s) - start))
# The suspects: t-<model>-<licensee>.ply (licensee "nobody": the original).
names=(ann ben cid dan eve)
mapfile -t mlist <<<"$models"
for ((t = 0; t < TRIALS + NOBODY; ++t)); do
  m=${mlist[$((t * 7919 % ${#mlist[@]}))]}
  if [ $t -lt $TRIALS ]; then
    l=${names[$((t * 104729 / 7 % 5))]}
    in="$WORK/out/cat/$m/$l.${m##*.}"
  else
    l=nobody
    in="$WORK/cat/$m"
  fi
  $MM attack crop:30 --seed $((t + 1)) -i "$in" -o "$WORK/suspects/$t-$m-$l.ply" -q
done
cat >"$WORK/trace.json" <<JSON
{ "kind": "trace", "inputs": ["suspects/*"], "out": "trace", "registry": "out/registry.sqlite",
  "key_file": "key.bin" }
JSON
start=$(date +%s)
$MM batch "$WORK/trace.json" -q --jobs 2 || true # exit 5 when a suspect could not be read
trace_s=$(($(date +%s) - start))
echo "$embed_s $trace_s" >"$OUT/seconds.txt"
fi
read -r embed_s trace_s <"$OUT/seconds.txt"
cp "$WORK/trace/trace-report.json" "$OUT/trace-report.json"
cp "$WORK/trace/trace-report.csv" "$OUT/trace-report.csv"
cp "$WORK/out/batch-report.json" "$OUT/embed-report.json"
python3 - "$OUT" "$TRIALS" "$NOBODY" "$embed_s" "$trace_s" <<'PY'
import json, math, re, sys
out, trials, nobody, embed_s, trace_s = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
rep = json.load(open(out + "/trace-report.json"))
rows = rep["suspects"]
traced = wrong = missed = failed = framed = model_ok = model_named = 0
per_model = {}
for r in rows:
    name = r.get("suspect", "").split("/")[-1]
    mt = re.match(r"(\d+)-(.+)-(\w+)\.ply$", name)
    if not mt:
        continue
    t, model, lic = mt.groups()
    acc = r.get("licensee")
    pm = per_model.setdefault(model, [0, 0])
    if not r.get("ok", False):
        failed += 1
        if lic != "nobody":
            pm[1] += 1
        continue
    if lic == "nobody":
        framed += acc is not None
        continue
    pm[1] += 1
    if acc == lic:
        traced += 1
        pm[0] += 1
        model_named += 1
        model_ok += (r.get("model") or "").split("/")[-1] == model
    elif acc is None:
        missed += 1
    else:
        wrong += 1
n = trials
# Wilson lower bound of the traced fraction.
p = traced / n if n else 0
z = 1.96
lo = (p + z * z / (2 * n) - z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))) / (1 + z * z / n) if n else 0
lines = [
    "# Cropped copies traced (crop:30, surface-private, 64 bits, MRMS 0.02 %)",
    "",
    f"{trials} cropped copies of 9 models x 5 licensees (data/cache/unseen4), {nobody} crops of the unmarked originals; one trace job (candidates: the 8 nearest shapes).",
    "",
    f"- traced to their licensee: {traced} of {trials} ({100 * p:.1f} %, 95 % Wilson lower bound {100 * lo:.1f} %)",
    f"- no licensee: {missed}; another licensee accused: {wrong}; failed to read: {failed}",
    f"- the report's model is the model cropped, among the traced: {model_ok} of {model_named}",
    f"- crops of the unmarked originals accusing anyone: {framed} of {nobody}",
    f"- embed job {embed_s} s, trace job {trace_s} s ({trials + nobody} suspects, 2 workers)",
    "",
    "| model | traced | crops |",
    "|---|---|---|",
]
for m in sorted(per_model):
    lines.append(f"| {m} | {per_model[m][0]} | {per_model[m][1]} |")
open(out + "/README.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
