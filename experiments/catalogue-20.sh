# SPDX-License-Identifier: GPL-3.0-or-later
# Sourced by experiments/throughput.sh and experiments/mpi-vs-jobs.sh: the
# 20 models (0.8k-38k vertices) of the throughput measurements, from the
# fetched meshes and the first three unseen sets (measured for speed only).
#   catalogue_20 DIR   copies them into DIR/cat and prints their job inputs
#                      ("cat/NAME", comma-separated)
catalogue_20() {
  local dir=$1 d M=data/cache
  for d in meshes unseen unseen2 unseen3; do bash data/fetch.sh $([ $d = meshes ] || echo --$d) >/dev/null; done
  mkdir -p "$dir/cat"
  cp $M/meshes/{armadillo,bunny00,camel,cow,elephant,fandisk,man,mushroom}.off "$dir/cat/"
  cp $M/unseen/*.off $M/unseen2/{gaspra,phobos,trefoil}.off $M/unseen3/{triceratops,wuson}.off \
    $M/unseen3/heart-5ch.stl $M/unseen3/pig.stl "$dir/cat/"
  [ "$(ls "$dir/cat" | wc -l)" -ge 20 ] || { echo "catalogue_20: fewer than 20 models" >&2; return 1; }
  ls "$dir/cat" | head -n 20 | sed 's#^#"cat/#; s#$#"#' | paste -sd,
}
