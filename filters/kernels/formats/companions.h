// SPDX-License-Identifier: GPL-3.0-or-later
// Companion files: what a model names beside itself and needs to open as
// it was made (an OBJ's material libraries and the textures they name). They
// are not models; a licensee's copy gets them beside it, byte for byte, so
// that the copy's folder opens textured on its own.
//
// Names come from an untrusted file: only relative names are followed ('\\'
// read as '/', as viewers do with OBJ files from Windows; "." parts
// dropped; a ".." part, an absolute name or a drive letter refused), and only
// to regular files whose real path lies inside the model's folder (the
// input policy, file_policy.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace meshmark
{
/// A companion file is read whole up to this size (a texture of 8k x 8k
/// RGBA is 256 MiB uncompressed; image files are smaller).
constexpr std::uint64_t kMaxCompanionBytes = std::uint64_t(512) << 20;

struct Companion
{
  std::string name;    ///< relative to the model's folder, as read ("\\" as "/", no "." parts)
  std::string bytes;   ///< its content (empty when problem is set)
  std::string problem; ///< why it was not read or not copied ("" when fine)
  std::string status;  ///< after CopyCompanions: "copied" or "in place"
};

/// A name a model gives for a file beside it as a path relative to the
/// model's folder ('\\' read as '/', "." and empty parts dropped), or "" when
/// it would leave the folder (absolute, a drive letter, a ".." part, a NUL).
std::string CompanionRelativeName(std::string name);

/// The companions a model names (for an OBJ: its mtllib files, then the
/// textures each library names, relative to the library's folder; for a
/// glTF: its external images, and its external buffers that hold no
/// marked positions, which each copy writes anew), each read or with its
/// problem ("missing", refused by the input policy). Other formats have none. Throws InputError
/// when the model itself cannot be read.
std::vector<Companion> ModelCompanions(const std::string& model);

/// Copies the companions of model beside copy (the same relative names
/// under copy's folder, making the folders a name holds), each atomically
/// and through the output policy. A companion already there with the same
/// bytes (or the model's own, when copy is beside the model) is left "in
/// place"; one there with other bytes is not replaced (its problem says
/// so). Returns every companion with its status or problem.
std::vector<Companion> CopyCompanions(const std::string& model, const std::string& copy);
} // namespace meshmark
