// SPDX-License-Identifier: GPL-3.0-or-later
// Decoy models for tracing experiments and benchmarks (synthetic_registry
// --records, trace_bench): a real model's original stretched in a random
// frame, with its shape summary and a surface-private record holding its
// registration reference, signed with the key, so that a trace ranks and
// reads a decoy as it would a real model.
#pragma once

#include "crypto/keyed_prf.h"
#include "mesh/mesh_types.h"

#include <nlohmann/json.hpp>

#include <string>

namespace meshmark
{
/// m stretched about its centroid by factors drawn in [0.5, 1.5) (the
/// largest at least 5 % above the smallest, so that no decoy is its model
/// again) along the axes of a random frame.
TriMesh StretchedDecoy(const TriMesh& m, KeyedStream& ks);

struct DecoyRow
{
  std::string shape;  // the registry's shape text (ShapeSummary::DescriptorJson)
  std::string record; // the record file's text
};
/// The decoy's shape text, and the real model's surface-private record
/// (`record`: its members without "mac") with the decoy's registration
/// reference, signed with key.
DecoyRow MakeDecoyRow(const TriMesh& decoy, const nlohmann::json& record, const std::string& key);
} // namespace meshmark
