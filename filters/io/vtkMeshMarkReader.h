// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkReader
 * @brief Reads a surface mesh from any format MeshMark accepts, chosen by the
 * file name's extension: .vtp, .vtk (legacy polydata), .ply (ASCII or
 * binary), .ply.gz, .obj, .stl, .off, .off.gz, .js (the JavaScript mesh
 * modules of npm packages), and glTF 2.0 (.gltf, .glb: the default scene's
 * triangle primitives in world coordinates, filters/kernels/formats/gltf.h)
 * Draco (.drc) and 3MF (.3mf: the build flattened, formats/threemf.h).
 *
 * Every file is untrusted input. PLY, legacy VTK, STL, OFF, OBJ, gzip and .js
 * are read by MeshMark's own parsers (filters/kernels/formats/mesh_readers.h),
 * which check every count against the file size and the limits below before
 * allocating; VTP goes to VTK's reader after a validating pre-pass (counts,
 * data headers, XML nesting depth). An OBJ gives one point per "v" line
 * (VTK's reader splits them at texture seams), "MaterialIds" per face and
 * "MaterialNames" in the field data. Bad
 * input (missing, empty, truncated or garbage file, counts over the limits,
 * non-finite coordinates, no polygonal faces, unknown extension) raises
 * vtkErrorMacro with a message naming the file and the problem, and leaves
 * the output empty. Point and cell attributes of legacy VTK files are
 * checked and not kept; PLY normals and colours are kept ("Normals", "RGB"),
 * and texture coordinates ("TCoords") of PLY and OBJ.
 */
#pragma once

#include "MeshMarkIOModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <string>

class MESHMARKIO_EXPORT vtkMeshMarkReader : public vtkPolyDataAlgorithm
{
public:
  static vtkMeshMarkReader* New();
  vtkTypeMacro(vtkMeshMarkReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// File to read. Default: none.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  /// Refuse a file without polygonal faces (every stage needs a surface).
  /// Default: on; off reads points and lines too (a histogram to render).
  vtkSetMacro(RequireFaces, bool);
  vtkGetMacro(RequireFaces, bool);
  vtkBooleanMacro(RequireFaces, bool);

  /// Most vertices a file may declare (checked before allocating).
  /// Default: 20 million; at most 1e12.
  vtkSetMacro(MaxVertices, vtkIdType);
  vtkGetMacro(MaxVertices, vtkIdType);

  /// Cap on the expanded size of a gzip file, in MiB. Default: 2048; at
  /// most 2^30. A cap outside its range fails the read.
  vtkSetMacro(MaxGzipMiB, vtkIdType);
  vtkGetMacro(MaxGzipMiB, vtkIdType);

  /// The defaults new readers start from (the command's --max-vertices and
  /// --max-gz-size set them for every reader of a run).
  static void SetDefaultLimits(vtkIdType maxVertices, vtkIdType maxGzipMiB);

  /// The format the extension selects ("vtp", "vtk", "ply", "obj", "stl",
  /// "off", "js"), or "" if the extension is unknown. ".gz" is stripped.
  static std::string FormatOf(const std::string& fileName, bool* gzipped = nullptr);

  /// Space-separated list of the accepted extensions, for help texts.
  static const char* SupportedExtensions();

protected:
  vtkMeshMarkReader();
  ~vtkMeshMarkReader() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  bool RequireFaces = true;
  vtkIdType MaxVertices;
  vtkIdType MaxGzipMiB;
  vtkMeshMarkReader(const vtkMeshMarkReader&) = delete;
  void operator=(const vtkMeshMarkReader&) = delete;
  char* FileName = nullptr;
};
