#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The fuzz targets (fuzz/): built with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer.
#   scripts/fuzz.sh replay          build, then run every committed input
#                                   (fuzz/corpus/<target>/, crashers
#                                   included) once: CI does this
#   scripts/fuzz.sh run SECONDS [T] fuzz each target (or T) for SECONDS,
#                                   growing build-fuzz/corpus/<target>/;
#                                   crashers land in build-fuzz/crashes/
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
B=$here/build-fuzz
cmd=${1:-replay}
export CCACHE_BASEDIR=$here
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S "$here/fuzz" -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" >/dev/null
targets=(off ply vtk stl obj js gz vtp record payload registry gltf drc 3mf)
build=()
for t in "${targets[@]}"; do build+=("fuzz_$t"); done
cmake --build "$B" -j"${JOBS:-2}" --target "${build[@]}" >/dev/null
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$here/fuzz/lsan.supp:print_suppressions=0
case $cmd in
  replay)
    for t in "${targets[@]}"; do
      n=$(find "$here/fuzz/corpus/$t" -type f | wc -l)
      "$B/fuzz_$t" -runs=0 "$here/fuzz/corpus/$t" >"$B/replay-$t.log" 2>&1 ||
        { tail -40 "$B/replay-$t.log"; echo "fuzz replay: $t failed" >&2; exit 1; }
      echo "fuzz replay: $t: $n inputs clean"
    done ;;
  run)
    secs=${2:?seconds}
    [ -n "${3:-}" ] && targets=("$3")
    mkdir -p "$B/crashes"
    for t in "${targets[@]}"; do
      mkdir -p "$B/corpus/$t"
      "$B/fuzz_$t" -max_total_time="$secs" -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 \
        -artifact_prefix="$B/crashes/$t-" "$B/corpus/$t" "$here/fuzz/corpus/$t" \
        >"$B/run-$t.log" 2>&1 || echo "fuzz: $t stopped with a finding (see $B/crashes)"
      grep -E "stat::number_of_executed_units|stat::peak_rss_mb|cov:" "$B/run-$t.log" | tail -3 | tr '\n' ' '
      echo " <- $t"
    done ;;
  *) echo "usage: scripts/fuzz.sh replay | run SECONDS [TARGET]" >&2; exit 2 ;;
esac
