// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkWriter
 * @brief Writes a surface mesh in the format its extension names: .vtp
 * (default; VTK XML, appended raw binary, zlib-compressed, as ParaView
 * writes), .vtk (legacy, binary), .ply (binary), .obj, .stl (binary), .off.
 *
 * The file is written atomically: to a temporary file in the same folder,
 * then renamed over the target, so a failure never leaves a partial file
 * and never destroys an existing one.
 */
#pragma once

#include "MeshMarkIOModule.h"
#include "vtkWriter.h"

#include <string>

class vtkPolyData;

class MESHMARKIO_EXPORT vtkMeshMarkWriter : public vtkWriter
{
public:
  static vtkMeshMarkWriter* New();
  vtkTypeMacro(vtkMeshMarkWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Target file. Default: none.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  /// The file the output is a copy of (the mesh as read), or none. When
  /// both are PLY (or both .ply.gz) and the mesh has the file's vertices,
  /// the output is that file's bytes with only the vertices' positions
  /// (and normals, where it has them) replaced: every property, element
  /// and header line kept. Otherwise the mesh is written as usual.
  vtkSetStringMacro(LikeFile);
  vtkGetStringMacro(LikeFile);

  /// Format for a file name ("vtp", "vtk", "ply", "obj", "stl", "off"), or "".
  /// A ".ply.gz" or ".off.gz" name is written gzip-compressed (gzipped, if
  /// given, says so); another ".gz" is no format.
  static std::string FormatOf(const std::string& fileName, bool* gzipped = nullptr);
  static const char* SupportedExtensions();

  /// Writes pd to fileName atomically (a copy of likeFile, if given, as
  /// LikeFile says); returns "" or an error message.
  static std::string WritePolyData(vtkPolyData* pd,
    const std::string& fileName,
    const std::string& likeFile = "");

protected:
  vtkMeshMarkWriter();
  ~vtkMeshMarkWriter() override;
  void WriteData() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

private:
  vtkMeshMarkWriter(const vtkMeshMarkWriter&) = delete;
  void operator=(const vtkMeshMarkWriter&) = delete;
  char* FileName = nullptr;
  char* LikeFile = nullptr;
};
