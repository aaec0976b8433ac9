// SPDX-License-Identifier: GPL-3.0-or-later
// The secret key of a stage, in one place for every filter that takes one:
// raw bytes (C++ and the command), or a key file whose bytes are read when
// the stage runs (ParaView: a file name is all a state file or a trace
// saves), else the MESHMARK_KEY environment variable. Never printed.
#pragma once

#include <cstdint>
#include <string>

namespace meshmark
{
/// A key file longer than this is not a key (a device such as /dev/zero
/// would otherwise be read until memory runs out).
constexpr std::uint64_t kMaxKeyFileBytes = std::uint64_t(1) << 20;

/// A key file's bytes, one trailing "\n" or "\r\n" stripped, as the command
/// reads --key-file. Throws InputError when the file cannot be read, is
/// longer than kMaxKeyFileBytes or holds no key.
std::string ReadKeyFile(const std::string& path);

/// The key of a stage: `bytes` if set, else the bytes of `file` (as
/// ReadKeyFile), else MESHMARK_KEY. Throws InputError for an unreadable key
/// file, std::invalid_argument when there is no key at all.
std::string ResolveStageKey(const std::string& bytes, const std::string& file);
/// Whether any source of a key is there (bytes, a file, MESHMARK_KEY).
bool StageKeyAvailable(const std::string& bytes, const std::string& file);
} // namespace meshmark
