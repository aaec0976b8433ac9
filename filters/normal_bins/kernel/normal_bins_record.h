// SPDX-License-Identifier: GPL-3.0-or-later
// The owner's record of a Benedens normal-bin mark: everything extraction
// needs besides the key and the suspect mesh, and nothing of the key.
//
// A JSON object: format and version; the method parameters; all n
// candidate bins (centre, radius, 2D frame, original centre of mass, face
// count, eligibility); the registration reference (moment frame, scale,
// diagonal, surface samples of the original); the mesh's size. Which m
// bins carry bits, and in what order, comes from the key. The record is
// authenticated: "mac" holds HMAC-SHA-256 (libsodium) of the compact JSON
// dump of the other members, keyed with a subkey of the secret key
// (KeyedStream purpose "normal-bin-record-mac"). Doubles are written in
// shortest round-trip form, so a parsed record dumps to the same bytes.
#pragma once

#include "geometry/registration.h"
#include "normal_bins_watermark.h"

#include <string>

namespace meshmark
{
struct NormalBinRecord
{
  NormalBinLayout layout;
  RegistrationReference reference;
  NormalBinOptions options;
  bool equal_regions = false;
  std::size_t bits = 0; // m
  std::size_t vertices = 0, faces = 0;
};

/// The record as signed JSON text (pretty-printed, "mac" included).
std::string WriteNormalBinRecord(const NormalBinRecord& r, const std::string& key);

/// Parse and authenticate. Throws InputError with a reason a person can
/// act on: not JSON (truncated?), not a record, a MAC that does not match
/// (edited, or another key).
NormalBinRecord ReadNormalBinRecord(const std::string& text, const std::string& key);

/// The record with its MAC recomputed under key (tests and the fuzzer use
/// it to reach the checks behind the MAC). Throws InputError if not JSON.
std::string ResignNormalBinRecord(const std::string& text, const std::string& key);

/// Only the candidate bins (centres, radii), without authentication: to
/// keep a second mark away from another owner's bins.
void ReadRecordBins(const std::string& text,
  std::vector<Direction>& centres,
  std::vector<double>& radii);
} // namespace meshmark
