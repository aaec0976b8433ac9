// SPDX-License-Identifier: GPL-3.0-or-later
// The io stages: reading and writing mesh files, each parameter bound to
// its property
// (pipelines/stage_bindings.h; compiled into the pipelines library).
#include "stage_bindings.h"

#include "vtkMeshMarkReader.h"
#include "vtkMeshMarkWriter.h"

namespace meshmark::detail::stage_folders
{
void io(StageFolder& folder)
{
  {
    auto d = Stage("read",
      "vtkMeshMarkReader",
      "Reader",
      "read a mesh file",
      { FileParam("file", "FileName", true, "the file to read"),
        BooleanParam("require_faces",
          "RequireFaces",
          "refuse a file without polygonal faces (off: points and lines too)") });
    d.params[1].default_value = "true";
    d.help = std::string("read a mesh file (") + vtkMeshMarkReader::SupportedExtensions() + ")";
    d.inputs.clear();
    d.failure = RunError::Input;
    folder.Add(d,
      Factory<vtkMeshMarkReader>(),
      { MM_BIND(vtkMeshMarkReader, FileName), MM_BIND(vtkMeshMarkReader, RequireFaces) });
  }
  {
    auto d = Stage("write",
      "vtkMeshMarkWriter",
      "Writer",
      "write a mesh file",
      { WrittenFile(FileParam("file", "FileName", true, "the file to write (atomically)")),
        FileParam("like",
          "LikeFile",
          false,
          "the file the mesh was read from: a PLY copy of a PLY keeps its every property, "
          "element and header line, only the vertices' positions and normals replaced") });
    d.help = std::string("write a mesh file atomically (") +
             vtkMeshMarkWriter::SupportedExtensions() + ")";
    d.outputs.clear();
    d.failure = RunError::Output;
    folder.Add(d,
      Factory<vtkMeshMarkWriter>(),
      { MM_BIND(vtkMeshMarkWriter, FileName), MM_BIND(vtkMeshMarkWriter, LikeFile) });
  }
}
} // namespace meshmark::detail::stage_folders
