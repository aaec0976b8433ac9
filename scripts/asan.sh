#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The whole project built with clang under AddressSanitizer and UBSan in
# build-asan/, then the whole test suite (but the ParaView plugin's, which
# loads into ParaView's own uninstrumented process), and the pipeline fuzz
# target's corpus. Not part of CI (it takes about as long again as the
# normal build and tests); run it before a release:
#   scripts/asan.sh [ctest arguments]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
export CCACHE_BASEDIR=$here CCACHE_NOHASHDIR=1
cmake -S "$here" -B "$here/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMESHMARK_SANITIZE=ON \
  -DMESHMARK_BUILD_BENCHMARKS=OFF -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ >/dev/null
cmake --build "$here/build-asan" -j"${JOBS:-2}"
export ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
"$here/build-asan/fuzz_pipeline" -runs=0 "$here/fuzz/corpus/pipeline"
ctest --test-dir "$here/build-asan" --output-on-failure -j"${JOBS:-2}" -E '^paraview' "$@"
