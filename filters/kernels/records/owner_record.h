// SPDX-License-Identifier: GPL-3.0-or-later
// What the owner's records of the private methods share (normal-bins,
// geodesic-private, surface-private): signed JSON text whose last member
// "mac" is HMAC-SHA-256 of the file's bytes before it, under a subkey of
// the secret key (one purpose per record kind), checked before anything is
// parsed (records of the earlier layout, whose MAC covers the compact dump
// of the other members, stay readable: a parse bounded in size and depth,
// then their MAC); a format name and version, the registration reference,
// and reading the record file a filter names.
#pragma once

#include "geometry/registration.h"
#include "mesh/mesh_types.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace meshmark
{
/// body with its "mac" added, pretty-printed (one space), newline-ended.
std::string WriteSignedRecord(nlohmann::json body, const std::string& key, const char* purpose);

/// The versions of a record format a reader accepts: oldest to newest (an
/// int: that one alone).
struct RecordVersions
{
  RecordVersions(int only) // NOLINT: an int is the common case
    : oldest(only)
    , newest(only)
  {
  }
  RecordVersions(int first, int last)
    : oldest(first)
    , newest(last)
  {
  }
  int oldest, newest;
};

/// Parses text as a record of this format and version and checks its MAC;
/// returns the members without "mac". Throws InputError with a reason a
/// person can act on: not JSON (truncated?), not such a record, another
/// version, no MAC, a MAC that does not match (edited, or another key).
/// `what` names the kind in messages ("a normal-bins record").
nlohmann::json ReadSignedRecord(const std::string& text,
  const std::string& key,
  const char* format,
  RecordVersions version,
  const char* purpose,
  const char* what);

/// Only the format and version checks of ReadSignedRecord (no MAC): for
/// tools that re-sign or read public parts. Throws InputError.
nlohmann::json ParseRecordText(const std::string& text,
  const char* format,
  RecordVersions version,
  const char* what);

/// The record text re-signed under key (format and version checked, the
/// old MAC dropped): for tools and fuzzers that must reach the checks
/// behind the MAC. Throws InputError.
std::string ResignRecord(const std::string& text,
  const std::string& key,
  const char* format,
  RecordVersions version,
  const char* purpose,
  const char* what);

/// The reference as record members: centre, axes, eigenvalues, scale,
/// diagonal and the points (3 per sample). ParseRegistrationReference reads
/// it back exactly.
nlohmann::json RegistrationReferenceJson(const RegistrationReference& r);
/// Throws nlohmann::json exceptions for missing members (the callers turn
/// them into "incomplete record").
RegistrationReference ParseRegistrationReference(const nlohmann::json& j);
/// Values an authentic reference holds: finite, a positive scale and
/// diagonal, orthonormal axes, xyz triples of finite points. Throws
/// InputError "the record holds impossible values: ..." otherwise.
void CheckRegistrationReference(const RegistrationReference& r);

/// A record member that must be an integer in [0, hi] / a finite number;
/// InputError "the record is damaged: WHAT is not a count" (or "... holds
/// impossible values") otherwise.
std::size_t RecordCount(const nlohmann::json& v, const char* what, std::size_t hi);
double RecordFinite(const nlohmann::json& v, const char* what);

/// An owner's record longer than this is refused (the dragon's is 120 KB).
constexpr std::uint64_t kMaxRecordFileBytes = std::uint64_t(256) << 20;
/// A record of the earlier layout (its MAC over the parsed members) is
/// parsed before its MAC can be checked, so it is refused beyond this size.
constexpr std::uint64_t kMaxLegacyRecordBytes = std::uint64_t(64) << 20;
/// A record nests a few levels (an object of arrays of numbers).
constexpr std::size_t kMaxRecordDepth = 16;

/// The bytes of the record file a private extraction was given; InputError
/// "record PATH: ..." when it cannot be read or is longer than
/// kMaxRecordFileBytes, std::invalid_argument when no file was given
/// (`method` names the method in the message).
std::string ReadRecordFile(const std::string& path, const char* method);

/// The record at path parsed by parse(text) (e.g. ReadNormalBinRecord with
/// the key); its InputError prefixed with the path, so the user knows
/// which file was refused.
template<class Parse>
auto ReadOwnerRecord(const std::string& path, const char* method, Parse parse)
{
  const std::string text = ReadRecordFile(path, method);
  try
  {
    return parse(text);
  }
  catch (const InputError& e)
  {
    throw InputError(path + ": " + e.what());
  }
}

/// N for a private extraction: asked (0: the record's), which must be the
/// record's. Throws std::invalid_argument.
std::size_t RecordBits(std::size_t asked, std::size_t recorded);
} // namespace meshmark
