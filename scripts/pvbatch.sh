#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# bash scripts/pvbatch.sh SCRIPT.py [ARGS]: as scripts/pvpython.sh, with pvbatch.
exec bash "$(dirname "${BASH_SOURCE[0]}")/pvpython.sh" --pvbatch "$@"
