#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Speed and memory on the 437k-vertex dragon, and batch throughput: the
# tables of docs/speed.md. Medians of REPS runs (default 5); run
# it on an otherwise idle machine. Writes experiments/results/speed/ (the Google
# Benchmark JSON, the CSVs and report.md).
#   experiments/speed.sh
# Needs a Release build with the benchmarks (the default) and data/fetch.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
B=${MESHMARK_BIN:-$here/build/bin}
MM=$B/meshmark
DATA=${MESHMARK_DATA:-$here/data/cache/meshes}
OUT=${SPEED_OUT:-$here/experiments/results/speed}
REPS=${REPS:-5}
# A quick try of the script itself: SPEED_MESH=1 SPEED_INPUT=bunny00.off
# REPS=1 SPEED_CATALOGUE="$DATA/cow.off $DATA/fandisk.off" (mesh 1 of the
# benchmarks, the CLI on bunny00, a catalogue of two models).
M=${SPEED_MESH:-2}
INPUT=${SPEED_INPUT:-dragon_vrip.ply.gz}
mkdir -p "$OUT"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf 'speed bench key' >"$work/key"
P=0123456789abcdef
# SPEED_PARTS: which measurements to (re)run, default all; the report is
# made from whatever $OUT holds.
PARTS=${SPEED_PARTS:-"stages1 stages2 whole memory throughput perfile"}
part() { [[ " $PARTS " == *" $1 "* ]]; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
say() { echo "speed: $*" >&2; }

# 1. The stages alone (Google Benchmark; the fixture's meshes are read and
#    sanitized once). Mesh 2 of the benchmarks is the dragon.
gb() { # gb BINARY THREADS FILTER
  say "$1, $2 thread(s): $3"
  MESHMARK_BENCH_THREADS=$2 MESHMARK_DATA=$DATA "$B/$1" --benchmark_filter="$3" \
    --benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=true \
    --benchmark_out="$OUT/$1-t$2.json" --benchmark_out_format=json >/dev/null
}
if part stages1; then
gb speed_bench 1 "(ReadVtp|ReadFetched|Sanitize|WriteVtp)/$M\$"
gb cho_bench 1 "(Embed/cho_mean|Extract/cho_mean)/$M\$"
gb geodesic_bench 1 "(FastMarching/direct|GeodesicEmbed/var|GeodesicEmbed/mean|GeodesicExtract/var|GeodesicExtract/mean)/$M\$"
gb normal_bins_bench 1 "NormalBin(Embed|Extract)/$M\$"
fi
if part stages2; then
  gb geodesic_bench 2 "(GeodesicEmbed/var|GeodesicEmbed/mean)/$M\$"
  gb normal_bins_bench 2 "NormalBinEmbed/$M\$"
  gb surface_private_bench 2 "SurfacePrivate(Embed|Extract)/$M\$"
fi
ms() { # ms BINARY THREADS NAME: the median in ms
  [ -f "$OUT/$1-t$2.json" ] || return 0
  jq -r --arg n "$3" '[.benchmarks[] | select(.run_name == $n and
    (.aggregate_name == "median" or .aggregate_name == null))] | last | .real_time' \
    "$OUT/$1-t$2.json"
}

# 2. The whole path of a Cho embed, .vtp in and .vtp out, as a user runs it
#    (process start to exit), against reading and writing the .vtp.
"$MM" attack -i "$DATA/$INPUT" -o "$work/dragon.vtp" similarity --seed 1 -q
if part whole; then
say "whole path, cho-mean, .vtp in and out"
echo "run,process_s,reader_s,sanitize_s,embed_s,writer_s" >"$OUT/cho-whole-path.csv"
for r in $(seq "$REPS"); do
  /usr/bin/time -f %e -o "$work/t" "$MM" embed -i "$work/dragon.vtp" -o "$work/c.vtp" \
    --method cho-mean --key-file "$work/key" --payload $P -q --json >"$work/j"
  jq -r --arg r "$r" --arg t "$(cat "$work/t")" \
    '[$r, $t, .stage_seconds.reader, .stage_seconds.sanitize, .stage_seconds.embed,
      .stage_seconds.writer] | @csv' "$work/j" >>"$OUT/cho-whole-path.csv"
done
fi
col() { tail -n +2 "$1" | cut -d, -f"$2" | tr -d '"' | median; }

# 3. Peak memory per vertex, every method, on the dragon and on the dragon
#    after one Loop subdivision (1.75M vertices); all cores.
if part memory; then
say "memory: dragon after one Loop subdivision"
"$MM" attack -i "$work/dragon.vtp" -o "$work/dragon-loop.vtp" subdivide:loop -q
echo "mesh,vertices,method,seconds,peak_rss_kib,bytes_per_vertex" >"$OUT/memory.csv"
for mesh in dragon dragon-loop; do
  nv=$("$MM" info -i "$work/$mesh.vtp" -q --json | jq .sanitized.vertices)
  for m in cho-mean cho-var geodesic-mean geodesic-var normal-bins; do
    say "memory: $m on $mesh"
    rec=()
    [ $m = normal-bins ] && rec=(--record "$work/rec.json")
    /usr/bin/time -f '%e %M' -o "$work/t" "$MM" embed -i "$work/$mesh.vtp" -o "$work/m.vtp" \
      --method $m --key-file "$work/key" --payload $P "${rec[@]}" -q >/dev/null 2>&1
    read -r secs kib <"$work/t"
    echo "$mesh,$nv,$m,$secs,$kib,$((kib * 1024 / nv))" >>"$OUT/memory.csv"
  done
done
fi

# 4. Batch throughput: the fetched .off meshes (10 models) x 2 licensees,
#    files per second against --jobs and mpirun ranks; and the time per
#    file split into stages (one embed per model, its stage_seconds).
mkdir -p "$work/job/cat"
for f in ${SPEED_CATALOGUE:-$DATA/*.off}; do cp "$f" "$work/job/cat/"; done
# A quad test cube, and a 162-vertex ellipsoid too small for 64 geodesic
# strips: not catalogue models.
rm -f "$work/job/cat/cube_quad.off" "$work/job/cat/ellipsoid.off"
nfiles=$(find "$work/job/cat" -name '*.off' | wc -l)
cp "$work/key" "$work/job/key.bin"
if part throughput; then
echo "method,runner,workers,copies,seconds,copies_per_s" >"$OUT/throughput.csv"
mpi=()
command -v mpirun >/dev/null && mpi=(mpirun --allow-run-as-root --oversubscribe)
for m in cho-mean geodesic-var; do
  for runner in jobs mpi; do
    [ $runner = mpi ] && [ ${#mpi[@]} = 0 ] && continue
    for k in 1 2 3; do
      say "throughput: $m, $runner $k"
      rm -rf "$work/job/out"
      cat >"$work/job/job.json" <<JSON
{ "kind": "embed", "inputs": ["cat/*.off"], "out": "out", "key_file": "key.bin",
  "licensees": ["alice", "bob"], "method": "$m" }
JSON
      t0=$(date +%s.%N)
      if [ $runner = jobs ]; then
        "$MM" batch "$work/job/job.json" --jobs $k -q --json >"$work/j"
      else
        "${mpi[@]}" -np $k "$MM" batch "$work/job/job.json" --jobs 1 -q --json >"$work/j"
      fi
      t1=$(date +%s.%N)
      made=$(jq .copies_made "$work/j")
      awk -v m=$m -v r=$runner -v k=$k -v n="$made" -v a="$t0" -v b="$t1" \
        'BEGIN { printf "%s,%s,%d,%d,%.2f,%.3f\n", m, r, k, n, b - a, n / (b - a) }' \
        >>"$OUT/throughput.csv"
    done
  done
done
fi
if part perfile; then
echo "method,model,vertices,reader_s,sanitize_s,embed_s,writer_s,process_s" >"$OUT/per-file.csv"
for m in cho-mean geodesic-var; do
  for f in "$work"/job/cat/*.off; do
    /usr/bin/time -f %e -o "$work/t" "$MM" embed -i "$f" -o "$work/p.vtp" --method $m \
      --key-file "$work/key" --payload $P -q --json --threads 1 >"$work/j"
    jq -r --arg m $m --arg f "$(basename "$f")" --arg t "$(cat "$work/t")" \
      '[$m, $f, .vertices, .stage_seconds.reader, .stage_seconds.sanitize, .stage_seconds.embed,
        .stage_seconds.writer, ($t | tonumber)] | @csv' "$work/j" >>"$OUT/per-file.csv"
  done
done
fi

# The report.
{
  echo "# Speed and memory"
  echo
  echo "\`experiments/speed.sh\` on $(nproc) cores ($(date -u +%Y-%m-%d)), medians of $REPS runs."
  echo "The dragon: \`dragon_vrip.ply.gz\`, 437,645 vertices, sanitized."
  echo
  echo "## The stages on the dragon (Google Benchmark)"
  echo
  echo "| figure | threads | median |"
  echo "|---|---|---|"
  row() {
    if [ -n "$3" ] && [ "$3" != null ]; then printf '| %s | %s | %.0f ms |\n' "$1" "$2" "$3"
    else printf '| %s | %s | not measured |\n' "$1" "$2"; fi
  }
  row "read the fetched .ply.gz" 1 "$(ms speed_bench 1 BM_ReadFetched/$M)"
  row "read the .vtp meshmark writes" 1 "$(ms speed_bench 1 BM_ReadVtp/$M)"
  row "sanitize" 1 "$(ms speed_bench 1 BM_Sanitize/$M)"
  row "write the .vtp" 1 "$(ms speed_bench 1 BM_WriteVtp/$M)"
  row "cho-mean embed" 1 "$(ms cho_bench 1 BM_Embed/cho_mean/$M)"
  row "cho-mean extract" 1 "$(ms cho_bench 1 BM_Extract/cho_mean/$M)"
  row "fast marching, one source (set-up included)" 1 "$(ms geodesic_bench 1 BM_FastMarching/direct/$M)"
  row "geodesic-mean embed" 1 "$(ms geodesic_bench 1 BM_GeodesicEmbed/mean/$M)"
  row "geodesic-mean embed" 2 "$(ms geodesic_bench 2 BM_GeodesicEmbed/mean/$M)"
  row "geodesic-var embed" 1 "$(ms geodesic_bench 1 BM_GeodesicEmbed/var/$M)"
  row "geodesic-var embed" 2 "$(ms geodesic_bench 2 BM_GeodesicEmbed/var/$M)"
  row "geodesic-mean extract" 1 "$(ms geodesic_bench 1 BM_GeodesicExtract/mean/$M)"
  row "geodesic-var extract" 1 "$(ms geodesic_bench 1 BM_GeodesicExtract/var/$M)"
  row "normal-bins embed" 1 "$(ms normal_bins_bench 1 BM_NormalBinEmbed/$M)"
  row "normal-bins embed" 2 "$(ms normal_bins_bench 2 BM_NormalBinEmbed/$M)"
  row "normal-bins extract (registration included)" 1 "$(ms normal_bins_bench 1 BM_NormalBinExtract/$M)"
  row "surface-private embed" 2 "$(ms surface_private_bench 2 BM_SurfacePrivateEmbed/$M)"
  row "surface-private extract (registration included)" 2 "$(ms surface_private_bench 2 BM_SurfacePrivateExtract/$M)"
  echo
  echo "## The whole path of a Cho embed, .vtp in and out"
  echo
  c=$OUT/cho-whole-path.csv
  [ -f "$c" ] || echo "(not measured)"
  [ -f "$c" ] && proc=$(col "$c" 2) rd=$(col "$c" 3) sa=$(col "$c" 4) em=$(col "$c" 5) wr=$(col "$c" 6)
  [ -f "$c" ] && echo "\`meshmark embed -i dragon.vtp -o marked.vtp --method cho-mean\`, process start to exit:"
  [ -f "$c" ] && awk -v p="$proc" -v r="$rd" -v s="$sa" -v e="$em" -v w="$wr" 'BEGIN {
    printf "%.2f s; its stages: read %.2f s, sanitize %.2f s, embed %.2f s, write %.2f s.\n", p, r, s, e, w
    printf "The whole path is %.2f x read + write (%.2f s).\n", p / (r + w), r + w }'
  echo
  echo "## Peak memory per vertex (all cores)"
  echo
  echo "| mesh | vertices | method | seconds | peak RSS | per vertex |"
  echo "|---|---|---|---|---|---|"
  [ -f "$OUT/memory.csv" ] && tail -n +2 "$OUT/memory.csv" | while IFS=, read -r mesh nv m secs kib bpv; do
    awk -v a="$mesh" -v b="$nv" -v c="$m" -v d="$secs" -v e="$kib" -v f="$bpv" \
      'BEGIN { printf "| %s | %s | %s | %s | %.0f MiB | %s B |\n", a, b, c, d, e / 1024, f }'
  done
  echo
  echo "## Batch throughput ($nfiles models x 2 licensees)"
  echo
  echo "| method | runner | workers | copies | seconds | copies per second |"
  echo "|---|---|---|---|---|---|"
  [ -f "$OUT/throughput.csv" ] && tail -n +2 "$OUT/throughput.csv" | while IFS=, read -r m r k n s cps; do
    [ "$r" = jobs ] && r="--jobs" || r="mpirun -np"
    echo "| $m | $r $k | $k | $n | $s | $cps |"
  done
  echo
  echo "Time per file, one thread, split into stages (sums over the $nfiles models):"
  echo
  echo "| method | read | sanitize | embed | write | process |"
  echo "|---|---|---|---|---|---|"
  for m in cho-mean geodesic-var; do
    [ -f "$OUT/per-file.csv" ] && grep "^\"$m\"" "$OUT/per-file.csv" | tr -d '"' |
      awk -F, -v m=$m '{ r += $4; s += $5; e += $6; w += $7; p += $8 }
        END { printf "| %s | %.2f s | %.2f s | %.2f s | %.2f s | %.2f s |\n", m, r, s, e, w, p }'
  done
  true
} >"$OUT/report.md"
say "wrote $OUT/report.md"
cat "$OUT/report.md"
