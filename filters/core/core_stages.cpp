// SPDX-License-Identifier: GPL-3.0-or-later
// The core stages: the mesh made fit for the methods, and a marked copy
// put back into the structure it was read with, each parameter bound to its
// property
// (pipelines/stage_bindings.h; compiled into the pipelines library).
#include "stage_bindings.h"

#include "core_params.h"

#include "vtkMeshMarkRestore.h"
#include "vtkMeshSanitize.h"

namespace meshmark::detail::stage_folders
{
void core(StageFolder& folder)
{
  {
    auto d = Stage("sanitize",
      "vtkMeshSanitize",
      "Sanitize",
      "triangulate; drop degenerate and duplicate faces and unreferenced vertices",
      core_params::Sanitize());
    d.failure = RunError::Input;
    folder.Add(d,
      Factory<vtkMeshSanitize>(),
      { MM_BIND(vtkMeshSanitize, MergePoints),
        MM_BIND(vtkMeshSanitize, MergeTolerance),
        MM_BIND(vtkMeshSanitize, DropDuplicateFaces) });
  }
  // A marked copy put back into the structure the mesh was read with.
  {
    auto d = Stage("restore",
      "vtkMeshMarkRestore",
      "Restore Structure",
      "the mesh as read, its points moved as the marked copy moved them: polygons, unreferenced "
      "points and every array kept, normals recomputed",
      core_params::Restore());
    d.inputs = { Port("Original", "the mesh as read (the reader's output)"),
      Port("Marked", "its marked copy (an embedding's output)") };
    folder.Add(d,
      Factory<vtkMeshMarkRestore>(),
      { MM_BIND(vtkMeshMarkRestore, MergePoints), MM_BIND(vtkMeshMarkRestore, MergeTolerance) });
  }
}
} // namespace meshmark::detail::stage_folders
