// SPDX-License-Identifier: GPL-3.0-or-later
#include "attacks/attack_reorder.h"

#include "crypto/keyed_prf.h"

namespace meshmark
{
Reordering DrawReordering(std::uint64_t seed, std::size_t nv, std::size_t nf)
{
  KeyedStream rng(SeedKey(seed), "attack-reorder");
  Reordering r;
  r.vertex_order = rng.Permutation(nv);
  r.face_order = rng.Permutation(nf);
  return r;
}
} // namespace meshmark
