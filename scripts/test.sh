#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs the whole test suite (after scripts/setup.sh): GoogleTest kernels and
# filters, and the command-line cases, through CTest.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cmake --build build -j2
ctest --test-dir build --output-on-failure -j2 "$@"
