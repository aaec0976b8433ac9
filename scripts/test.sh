#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs the whole test suite (after scripts/setup.sh): GoogleTest kernels and
# filters, and the command-line cases, through CTest; then every committed
# fuzz input replayed under AddressSanitizer and UBSan (scripts/fuzz.sh).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# ccache: paths relative to the clone, so that a fresh clone elsewhere (CI)
# still hits the cache of an earlier build.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake --build build -j2
bash scripts/paraview.sh
ctest --test-dir build --output-on-failure -j2 "$@"
bash scripts/fuzz.sh replay
