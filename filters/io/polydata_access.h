// SPDX-License-Identifier: GPL-3.0-or-later
// Maps vtkPolyData onto the kernels' plain mesh types and back. For the
// filters' implementation files (it exposes kernel types, so keep it out of
// wrapped public headers).
#pragma once

#include "MeshMarkIOModule.h"
#include "mesh/mesh_types.h"
#include "vtkSmartPointer.h"

#include <string>
#include <utility>
#include <vector>

class vtkDataObject;
class vtkFieldData;
class vtkInformation;
class vtkInformationVector;
class vtkObject;
class vtkPolyData;

namespace meshmark
{
/// Copies points and triangles out of pd. Returns "" or why it cannot
/// (no points, or cells that are not triangles: run the sanitize stage).
MESHMARKIO_EXPORT std::string TrianglesFromPolyData(vtkPolyData* pd, TriMesh& mesh);

/// The mesh-access step of a filter's RequestData: TrianglesFromPolyData
/// of its input; when that fails, reports why as the filter's error (as
/// vtkErrorMacro in the filter would) and returns false.
MESHMARKIO_EXPORT bool InputTriangles(vtkObject* filter, vtkPolyData* input, TriMesh& mesh);

/// Declares an input port that takes a surface as a vtkPolyData or as a
/// composite dataset of them (a multiblock, as ParaView's glTF and
/// multi-piece readers give): for a filter's FillInputPortInformation,
/// after its superclass's.
MESHMARKIO_EXPORT void AcceptSurfaces(vtkInformation* info);
/// The surface on an input port (connection 0): its vtkPolyData, or a
/// composite's polydata leaves appended into `merged` (in the order of the
/// leaves: points, then cells, the arrays all leaves have), marked as one.
/// Null, after an error on `filter`, when the port holds neither, or a
/// leaf that is not a vtkPolyData; a port without a connection gives null
/// without an error.
MESHMARKIO_EXPORT vtkPolyData* InputSurface(vtkObject* filter,
  vtkInformationVector* port,
  vtkSmartPointer<vtkPolyData>& merged);
/// The same for a data object (null: an error).
MESHMARKIO_EXPORT vtkPolyData* SurfaceOf(vtkObject* filter,
  vtkDataObject* data,
  vtkSmartPointer<vtkPolyData>& merged);

/// out = structure, point/cell/field data of in, with points set to xyz
/// (kept in the input's point precision).
MESHMARKIO_EXPORT void CopyWithPoints(vtkPolyData* in,
  const std::vector<double>& xyz,
  vtkPolyData* out);

/// Adds a field data array of one value to fd: a double (vtkDoubleArray),
/// an int (vtkIntArray) or a text (vtkStringArray).
MESHMARKIO_EXPORT void AddFieldValue(vtkFieldData* fd, const char* name, double value);
MESHMARKIO_EXPORT void AddFieldInt(vtkFieldData* fd, const char* name, int value);
MESHMARKIO_EXPORT void AddFieldText(vtkFieldData* fd, const char* name, const std::string& value);

/// The points of pd as interleaved doubles.
MESHMARKIO_EXPORT std::vector<double> PointsOf(vtkPolyData* pd);

/// Adds double point arrays (name, one value per point) to pd.
MESHMARKIO_EXPORT void AddPointArrays(vtkPolyData* pd,
  const std::vector<std::pair<std::string, std::vector<double>>>& arrays);
/// Adds integer (id) cell arrays (one value per cell, -1 where missing).
MESHMARKIO_EXPORT void AddCellArrays(vtkPolyData* pd,
  const std::vector<std::pair<std::string, std::vector<int>>>& arrays);

/// A new polydata of the mesh's triangles (double points, no arrays).
MESHMARKIO_EXPORT vtkSmartPointer<vtkPolyData> PolyDataFromTriangles(const TriMesh& mesh);
} // namespace meshmark
