// SPDX-License-Identifier: GPL-3.0-or-later
// The one output policy and the one input policy (docs/untrusted-files.md). Every file a command
// writes is checked by CheckOutputFile, at planning time (so that a bad name fails before any work)
// and again by WriteFileAtomically when it is written; every file a batch job reads from its
// folders is checked by CheckInputFile.
//
// A run (a command, one batch task) declares what it reads and writes in
// a RunFiles scope: the input meshes, key files, records, the registry,
// the job or pipeline file, and every output. An output is refused when
//   - it exists and is not a regular file (a device, a FIFO, a folder, a
//     socket: -o /dev/null would replace the system's);
//   - it is the same file, by identity after links (device and inode; for
//     a new name, the resolved folder and the name), as anything else the
//     run reads or writes;
// and a key file is read as the key and as nothing else (a parser's message
// about a file that is not a mesh quotes its first bytes).
//   - the scope confines outputs to a folder (a batch's `out`) and its real
//     path (its folder with every link resolved) lies outside it.
// Outside any scope (a filter run from C++ or ParaView) only the first
// rule applies.
#pragma once

#include <stdexcept>
#include <string>

namespace meshmark
{
/// A file a run must not write or read (the command's usage error, exit 2).
class FilePolicyError : public std::invalid_argument
{
public:
  using std::invalid_argument::invalid_argument;
};

/// The files of one run. Scopes nest: a batch's job scope holds the job
/// file, key and registry; each task's scope adds its model and copies and
/// forgets them when it ends. Not copyable; one thread opens and closes
/// them (the checks themselves are thread-safe).
class RunFiles
{
public:
  RunFiles();
  ~RunFiles();
  RunFiles(const RunFiles&) = delete;
  RunFiles& operator=(const RunFiles&) = delete;
  /// Outputs checked from now on (in this scope and the ones it opens)
  /// must lie under dir's real path. dir must exist.
  void ConfineOutputsTo(const std::string& dir);
};

/// Declares a file the run reads (role names it in messages: "the input
/// mesh", "the registry"). Refuses (FilePolicyError) a key file of the run:
/// a parser's message about a file that is not a mesh quotes its bytes.
void DeclareInputFile(const std::string& path, const std::string& role);

/// Declares a key file of the run: read as the key and as nothing else
/// (FilePolicyError when it is also another input of the run).
void DeclareKeyFile(const std::string& path);

/// The output policy (above): refuses with FilePolicyError, else records
/// path as one of the run's outputs. Checking the same spelling again (a
/// file written twice, or planned then written) is allowed.
void CheckOutputFile(const std::string& path, const std::string& role = "the output");

/// The input policy of a batch: path must be a regular file (after links)
/// whose real path lies under within's real path. Throws FilePolicyError
/// naming the role ("the catalogue file x"), never quoting its content.
/// Declares it as an input of the run (declare: a file read only to
/// compare it, such as a registered copy a resumed job may make again, is
/// not).
void CheckInputFile(const std::string& path,
  const std::string& within,
  const std::string& role,
  bool declare = true);

/// The folder of path as written: "." for a bare name, "/" for a file at
/// the root.
std::string ParentFolder(const std::string& path);

/// path's real location: its longest existing prefix with every link
/// resolved, followed by the rest as written (names of files and folders
/// not made yet); "" when that rest holds "." or "..".
std::string RealLocation(const std::string& path);

/// Whether the real location of path lies under the folder dir (or is it).
bool IsWithin(const std::string& path, const std::string& dir);
} // namespace meshmark
