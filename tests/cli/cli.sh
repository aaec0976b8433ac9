#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Tests of the meshmark command as a user runs it, one case per call:
#   tests/cli/cli.sh CASE     run the case (CTest registers every one as cli.CASE)
#   tests/cli/cli.sh --list   the cases, "FILE CASE" per line
# The cases live in tests/cli/<command or concern>.sh, one function
# case_<name> each; lib.sh holds what they share. Needs MESHMARK (the
# binary), MESHMARK_DATA (fetched meshes) and MESHMARK_SOURCE_DATA (data/
# of the source tree).
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
case_files() { ls "$here"/*.sh | grep -v -e '/lib\.sh$' -e '/cli\.sh$'; }

if [ "${1:-}" = "--list" ]; then
  for f in $(case_files); do
    grep -o '^case_[a-z0-9_]*' "$f" | sed "s|^case_|$(basename "$f" .sh) |"
  done
  exit 0
fi

. "$here/lib.sh"
for f in $(case_files); do
  . "$f"
done
# An unknown case is a failure.
declare -F "case_${1:?case name}" >/dev/null || fail "no case '$1'"
"case_$1" && echo "PASS: $1"
