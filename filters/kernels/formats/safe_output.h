// SPDX-License-Identifier: GPL-3.0-or-later
// Output files that are complete or absent, never aliased with an input,
// and cleaned up after a failure, an interrupt or a dead owner.
//
// A file is written to a temporary file beside it, named
//   .<name>.mmtmp-<host>-<boot id>-<pid>-<n>
// (so that its owner is known), with every write and the close checked,
// fsync'd, renamed into place, and the folder fsync'd. While an
// OutputGroup is open, the renames wait for its Commit: a run that fails
// half-way leaves none of its outputs, and the files it would have
// replaced stay as they were.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace meshmark
{
/// Thrown when an output cannot be written (exit code 4 in the command).
class OutputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// True if the two paths name the same file: for existing files the same
/// device and inode; for a file that does not exist yet, the same resolved
/// parent folder (device and inode, after links) and the same name.
bool SameFile(const std::string& a, const std::string& b);

/// Who may read a file written: as the umask says (copies, reports), or
/// its owner alone (0600 whatever the umask: owner's records).
enum class FileAccess
{
  Umask,
  OwnerOnly
};

/// Writes bytes to path completely or not at all (see above), after the
/// output policy (CheckOutputFile, file_policy.h): its FilePolicyError
/// (an output that is a device, a pipe, or another file of the run)
/// propagates. Throws OutputError naming the path and the reason (disk
/// full, no permission).
void WriteFileAtomically(const std::string& path,
  const std::string& bytes,
  FileAccess access = FileAccess::Umask);

/// While alive, WriteFileAtomically defers its renames to Commit(); the
/// destructor of an uncommitted group removes the temporary files. One
/// group per process at a time (the command's run); thread-safe.
class OutputGroup
{
public:
  OutputGroup();
  ~OutputGroup();
  OutputGroup(const OutputGroup&) = delete;
  OutputGroup& operator=(const OutputGroup&) = delete;
  /// Renames every pending file into place, in the order written.
  void Commit();
  /// Removes the pending temporary files (also done by the destructor).
  void Abort();
};

/// Commits the open group, if any (Pipeline::Run calls it once its writers
/// have succeeded).
void CommitOpenOutputGroup();

/// Installs SIGINT/SIGTERM/SIGHUP handlers that remove this process's
/// temporary files and then die of the signal as before.
void InstallTempFileCleanup();

/// Removes the stale temporary files next to path: those made on this host
/// whose owner process is dead, or made before the last boot.
void RemoveStaleTempFiles(const std::string& path);

/// The name a temporary file for path gets (exposed for tests): it fits
/// NAME_MAX whatever the final name's length (a long name is shortened,
/// with a hash of it kept).
std::string TempFileName(const std::string& path);
} // namespace meshmark
