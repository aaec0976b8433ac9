// SPDX-License-Identifier: GPL-3.0-or-later
// Pieces of the command line shared by the subcommands: exit codes, key
// reading, file checks, reports.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

class vtkPolyData;

namespace meshmark
{
struct MeshReport;

/// Exit codes (listed in docs/usage.md, "Exit codes").
enum ExitCode
{
  kExitOk = 0,
  kExitFailure = 1, // a stage failed on valid input, or an internal error
  kExitUsage = 2,   // bad command line or pipeline description
  kExitInput = 3,   // unreadable or unusable input mesh / key file
  kExitOutput = 4,  // an output file could not be written
  kExitPartial = 5  // batch: the job ran, but some of its files failed (see its report)
};

/// An error that ends the command with a given exit code.
class CliError : public std::runtime_error
{
public:
  CliError(int code, const std::string& what)
    : std::runtime_error(what)
    , code(code)
  {
  }
  int code;
};

/// The key from --key-file (file bytes, one trailing "\n" or "\r\n"
/// stripped), else --key (warns: visible to other users), else the
/// MESHMARK_KEY environment variable. Throws CliError when there is none.
std::string ResolveKey(const std::string& keyFile, const std::string& keyOption);

/// Refuses an output whose extension no writer handles.
void CheckOutputExtension(const std::string& output);

nlohmann::json ReportToJson(const MeshReport& r);

/// Per-vertex displacement between two meshes with the same vertices, in
/// percent of the bounding-box diagonal of `before`; and the split seams:
/// vertices of `before` at the same position as an earlier one, and how
/// far `after` moved them apart from it (a seam opened).
struct VertexDistortion
{
  double rms_percent = 0;
  double max_percent = 0;
  std::size_t coincident_vertices = 0;
  std::size_t seams_opened = 0;    // of those, moved apart from their first copy
  double seam_gap_max_percent = 0; // the widest such gap
};
VertexDistortion MeasureVertexDistortion(vtkPolyData* before, vtkPolyData* after);

/// The version of the JSON the command prints (every object carries it as
/// "schema_version"; docs/usage.md, "JSON output").
constexpr int kJsonSchemaVersion = 1;

/// Prints a JSON document to stdout (pretty when not piped), with
/// "schema_version" added to an object.
void PrintJson(const nlohmann::json& j);
} // namespace meshmark
