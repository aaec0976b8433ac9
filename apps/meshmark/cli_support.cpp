// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_support.h"

#include "formats/safe_output.h"
#include "formats/text.h"
#include "trial_support.h"

#include "crypto/stage_key.h"
#include "formats/mesh_formats.h"
#include "geometry/mesh_geometry.h"
#include "mesh/mesh_cleaning.h"
#include "vtkMeshMarkWriter.h"

#include "vtkPolyData.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>

namespace meshmark
{
std::string ResolveKey(const std::string& keyFile, const std::string& keyOption)
{
  if (!keyFile.empty())
  {
    try
    {
      return ReadKeyFile(keyFile);
    }
    catch (const InputError& e)
    {
      throw CliError(kExitInput, e.what());
    }
  }
  if (!keyOption.empty())
  {
    std::cerr << "meshmark: warning: a key given with --key is visible to other users of this "
                 "machine (process list, shell history); prefer --key-file or MESHMARK_KEY\n";
    return keyOption;
  }
  if (const char* env = std::getenv("MESHMARK_KEY"))
  {
    if (*env)
      return env;
  }
  throw CliError(kExitUsage, "no key: give --key-file FILE or set MESHMARK_KEY");
}

void CheckOutputExtension(const std::string& output)
{
  if (vtkMeshMarkWriter::FormatOf(output).empty())
    throw CliError(kExitUsage,
      output + ": unknown output extension (accepted: " + vtkMeshMarkWriter::SupportedExtensions() +
        ")");
}

nlohmann::json ReportToJson(const MeshReport& r)
{
  return { { "vertices", r.vertices },
    { "faces", r.faces },
    { "closed", r.closed },
    { "boundary_edges", r.boundary_edges },
    { "nonmanifold_edges", r.nonmanifold_edges },
    { "components", r.components },
    { "duplicate_faces", r.duplicate_faces },
    { "degenerate_faces", r.degenerate_faces },
    { "non_triangles", r.non_triangles },
    { "unreferenced_vertices", r.unreferenced_vertices },
    { "coincident_vertices", r.coincident_vertices } };
}

VertexDistortion MeasureVertexDistortion(vtkPolyData* before, vtkPolyData* after)
{
  VertexDistortion d;
  const vtkIdType n = before->GetNumberOfPoints();
  if (n == 0 || after->GetNumberOfPoints() != n)
    return d;
  std::vector<double> xyz(3 * static_cast<std::size_t>(n));
  double sum = 0, mx = 0;
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3], q[3];
    before->GetPoint(i, p);
    after->GetPoint(i, q);
    std::copy(p, p + 3, &xyz[3 * static_cast<std::size_t>(i)]);
    const double e =
      (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
    sum += e;
    mx = std::max(mx, e);
  }
  const double diag = BoundingBoxDiagonal(xyz.data(), static_cast<std::size_t>(n));
  if (diag > 0)
  {
    d.rms_percent = 100.0 * std::sqrt(sum / static_cast<double>(n)) / diag;
    d.max_percent = 100.0 * std::sqrt(mx) / diag;
  }
  const SeamGaps seams = trials::OpenedSeams(before, after);
  d.coincident_vertices = seams.coincident;
  d.seams_opened = seams.opened;
  d.seam_gap_max_percent = seams.widest;
  return d;
}

void PrintJson(const nlohmann::json& doc)
{
  nlohmann::json j = doc;
  if (j.is_object() && !j.contains("schema_version"))
    j["schema_version"] = kJsonSchemaVersion;
  std::cout << JsonText(j, isatty(fileno(stdout)) ? 2 : -1) << std::endl;
}
} // namespace meshmark
