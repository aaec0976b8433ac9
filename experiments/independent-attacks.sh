#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The marks against attacks made by another tool (Open3D, through
# experiments/independent_attack.py; Debian's python3-open3d): each method
# embedded at the geometric operating point (--target-mrms 0.02), the copy
# written as PLY, attacked by Open3D, read back by `meshmark extract`.
# Writes OUT/results.csv (method, mesh, key, attack, ber) and OUT/report.md
# (mean BER per method and attack).
#   experiments/independent-attacks.sh OUT [MESH ...]   (default: the tuning
#   meshes bunny00.off armadillo.off)
# KEYS (default 3) keys per mesh; METHODS, ATTACKS (defaults below; the
# MeshLab remeshing, ATTACKS="mlremesh:1 mlremesh:2", also needs Debian's
# meshlab and xvfb-run).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
MM=${MESHMARK:-$here/build/bin/meshmark}
DATA=${MESHMARK_DATA:-$here/data/cache/meshes}
PY=${PYTHON_OPEN3D:-/usr/bin/python3}
out=${1:?usage: independent-attacks.sh OUT [MESH ...]}
shift
meshes=("$@")
[ ${#meshes[@]} -gt 0 ] || meshes=(bunny00.off armadillo.off)
KEYS=${KEYS:-3}
METHODS=${METHODS:-"cho-mean geodesic-var geodesic-robust normal-bins geodesic-private"}
ATTACKS=${ATTACKS:-"turn noise:0.02 noise:0.05 laplace:3 taubin:10 qem:50 qem:80 cluster:0.5 loop midpoint crop:10 crop:30 qem:50+noise:0.02+turn"}
"$PY" -c "import open3d" 2>/dev/null || {
  echo "independent-attacks: needs Open3D for $PY (apt-get install python3-open3d)" >&2
  exit 2
}
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
csv="$out/results.csv"
echo "method,mesh,key,attack,ber" >"$csv"
P=0123456789abcdef
for mesh in "${meshes[@]}"; do
  for method in $METHODS; do
    for k in $(seq 1 "$KEYS"); do
      printf 'independent-%s-%s' "$mesh" "$k" >"$work/key"
      rec=()
      if [ "$("$MM" methods --json | jq -r --arg m "$method" '.methods[] | select(.name == $m) | .needs_record')" = true ]; then
        rec=(--record "$work/rec.json")
      fi
      "$MM" embed --method "$method" --key-file "$work/key" --payload $P -i "$DATA/$mesh" \
        -o "$work/marked.ply" --target-mrms 0.02 "${rec[@]}" -q >/dev/null
      for spec in $ATTACKS; do
        cp "$work/marked.ply" "$work/a0.ply"
        step=0 ok=1
        IFS=+ read -r -a chain <<<"$spec"
        for a in "${chain[@]}"; do
          step=$((step + 1))
          "$PY" "$here/experiments/independent_attack.py" "$work/a$((step - 1)).ply" "$work/a$step.ply" "$a" \
            --seed "$k" 2>"$work/err" || { ok=0; break; }
        done
        ber=err
        if [ $ok = 1 ] && "$MM" extract --method "$method" --key-file "$work/key" -i "$work/a$step.ply" \
          --expect $P "${rec[@]}" --json -q >"$work/x.json" 2>"$work/err"; then
          ber=$(jq -r .ber "$work/x.json")
        fi
        echo "$method,$mesh,$k,$spec,$ber" >>"$csv"
      done
    done
    echo "independent-attacks: $mesh $method done" >&2
  done
done
# Mean BER per method and attack (errors counted apart).
awk -F, 'NR > 1 {
    key = $1 SUBSEP $4
    if ($5 == "err") err[key]++; else { s[key] += $5; n[key]++ }
    if (!($1 in seenm)) { seenm[$1] = 1; ms[++nm] = $1 }
    if (!($4 in seena)) { seena[$4] = 1; as[++na] = $4 }
  }
  END {
    printf "| attack |"; for (i = 1; i <= nm; i++) printf " %s |", ms[i]; printf "\n|---|"
    for (i = 1; i <= nm; i++) printf "---|"; printf "\n"
    for (j = 1; j <= na; j++) {
      printf "| %s |", as[j]
      for (i = 1; i <= nm; i++) {
        key = ms[i] SUBSEP as[j]
        if (n[key]) printf " %.3f", s[key] / n[key]; else printf " -"
        if (err[key]) printf " (%d err)", err[key]
        printf " |"
      }
      printf "\n"
    }
  }' "$csv" >"$out/table.md"
{
  ml=""
  case " $ATTACKS " in *" mlremesh:"*) ml="; MeshLab $(dpkg-query -W -f '${Version}' meshlab 2>/dev/null) for mlremesh" ;; esac
  echo "# Attacks by other tools (Open3D $("$PY" -c 'import open3d; print(open3d.__version__)')$ml)"
  echo
  echo "Meshes: ${meshes[*]}; $KEYS key(s) each; 64 bits at the geometric operating point"
  echo "(--target-mrms 0.02); mean raw BER. experiments/independent-attacks.sh; attack definitions in"
  echo "experiments/independent_attack.py."
  echo
  cat "$out/table.md"
} >"$out/report.md"
rm -f "$out/table.md"
echo "independent-attacks: wrote $out/report.md" >&2
