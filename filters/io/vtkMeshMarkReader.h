// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkReader
 * @brief Reads a surface mesh from any format MeshMark accepts, chosen by the
 * file name's extension: .vtp, .vtk (legacy polydata), .ply (ASCII or
 * binary), .ply.gz, .obj, .stl, .off, .off.gz and .js (the JavaScript mesh
 * modules of npm packages).
 *
 * VTK's readers are used where VTK has one; OFF, gzip and .js are read by
 * MeshMark's own kernels. Bad input (missing, empty, truncated or garbage
 * file, non-finite coordinates, no polygonal faces, unknown extension)
 * raises vtkErrorMacro with a message naming the file and leaves the output
 * empty.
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
  vtkMeshMarkReader(const vtkMeshMarkReader&) = delete;
  void operator=(const vtkMeshMarkReader&) = delete;
  char* FileName = nullptr;
};
