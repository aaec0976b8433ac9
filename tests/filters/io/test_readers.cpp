// SPDX-License-Identifier: GPL-3.0-or-later
// MeshMark's own PLY, legacy VTK and STL parsers against VTK's readers,
// which serve here as the reference only (they crash on malformed input,
// so the reader no longer uses them): the same points, bit for bit
// (float32 included), and the same cells, on every fetched PLY and on
// files VTK's writers make in every layout.
#include "formats/mesh_formats.h"
#include "formats/mesh_readers.h"
#include "test_support.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPLYReader.h"
#include "vtkPLYWriter.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyDataReader.h"
#include "vtkPolyDataWriter.h"
#include "vtkSTLReader.h"
#include "vtkSTLWriter.h"
#include "vtkStringArray.h"
#include "vtkXMLPolyDataWriter.h"

#include <gtest/gtest.h>

#include <dirent.h>
#include <fstream>

using namespace meshmark;

namespace
{
// Points as doubles (what GetPoint gives for float and double points) and
// the polygons, compared exactly.
void ExpectSame(vtkPolyData* ref, const MeshData& m, const std::string& what)
{
  ASSERT_EQ(static_cast<std::size_t>(ref->GetNumberOfPoints()), m.num_points()) << what;
  EXPECT_EQ(ref->GetPoints()->GetDataType() == VTK_FLOAT, m.single_precision) << what;
  std::size_t differing = 0;
  for (vtkIdType i = 0; i < ref->GetNumberOfPoints(); ++i)
  {
    double p[3];
    ref->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
    {
      const double mine = m.xyz[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k)];
      if (p[k] != mine && differing++ < 3)
        ADD_FAILURE() << what << ": point " << i << " VTK " << std::hexfloat << p[k] << " ours "
                      << mine << std::defaultfloat;
    }
  }
  EXPECT_EQ(differing, 0u) << what;
  vtkCellArray* polys = ref->GetPolys();
  ASSERT_EQ(static_cast<std::size_t>(polys->GetNumberOfCells()), m.polys.size()) << what;
  std::vector<Index> conn;
  vtkIdType n;
  const vtkIdType* ids;
  std::vector<Index> offsets{ 0 };
  for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
  {
    conn.insert(conn.end(), ids, ids + n);
    offsets.push_back(static_cast<Index>(conn.size()));
  }
  EXPECT_EQ(conn, m.polys.conn) << what;
  EXPECT_EQ(offsets, m.polys.offsets) << what;
}

vtkSmartPointer<vtkPolyData> VtkPly(const std::string& bytes)
{
  vtkNew<vtkPLYReader> r;
  r->ReadFromInputStringOn();
  r->SetInputString(bytes);
  r->Update();
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->ShallowCopy(r->GetOutput());
  return pd;
}

vtkSmartPointer<vtkPolyData> VtkLegacy(const std::string& bytes)
{
  vtkNew<vtkPolyDataReader> r;
  r->ReadFromInputStringOn();
  r->SetInputString(bytes);
  r->Update();
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->ShallowCopy(r->GetOutput());
  return pd;
}

std::string TempPath(const std::string& name)
{
  return testing::TempDir() + "/" + name;
}

// A fetched mesh carrying float points, a field-data string, a point-data
// array and a cell-data array, as MeshMark's own outputs do.
vtkSmartPointer<vtkPolyData> DecoratedCow(bool floatPoints)
{
  auto cow = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->DeepCopy(cow);
  if (floatPoints)
  {
    vtkNew<vtkPoints> f;
    f->SetDataTypeToFloat();
    f->DeepCopy(cow->GetPoints());
    pd->SetPoints(f);
  }
  vtkNew<vtkStringArray> s;
  s->SetName("WatermarkMethod");
  s->InsertNextValue("cho-mean with spaces");
  pd->GetFieldData()->AddArray(s);
  vtkNew<vtkFloatArray> d;
  d->SetName("Displacement");
  d->SetNumberOfComponents(3);
  d->SetNumberOfTuples(pd->GetNumberOfPoints());
  d->FillValue(0.25f);
  pd->GetPointData()->AddArray(d);
  vtkNew<vtkIntArray> bins;
  bins->SetName("BinId");
  bins->SetNumberOfTuples(pd->GetNumberOfPolys());
  bins->FillValue(3);
  pd->GetCellData()->AddArray(bins);
  return pd;
}
} // namespace

TEST(OwnReaders, EveryFetchedPlyGivesVtksPoints)
{
  const std::string dir = meshmark_test::DataPath("");
  DIR* d = opendir(dir.c_str());
  ASSERT_NE(d, nullptr) << dir;
  int compared = 0;
  while (dirent* e = readdir(d))
  {
    const std::string n = e->d_name;
    if (n.find(".ply") == std::string::npos)
      continue;
    std::string bytes = ReadFileBytes(dir + "/" + n);
    if (n.size() > 3 && n.compare(n.size() - 3, 3, ".gz") == 0)
      bytes = Gunzip(bytes, n);
    ExpectSame(VtkPly(bytes), ParsePly(bytes, n, {}), n);
    ++compared;
  }
  closedir(d);
  EXPECT_GE(compared, 1) << "no fetched PLY file in " << dir;
}

TEST(OwnReaders, PlyInEveryLayoutGivesVtksPoints)
{
  auto cow = DecoratedCow(false);
  for (int layout = 0; layout < 3; ++layout)
  {
    const std::string path = TempPath("cow" + std::to_string(layout) + ".ply");
    vtkNew<vtkPLYWriter> w;
    w->SetInputData(cow);
    w->SetFileName(path.c_str());
    if (layout == 0)
      w->SetFileTypeToASCII();
    else
    {
      w->SetFileTypeToBinary();
      if (layout == 2)
        w->SetDataByteOrderToBigEndian();
    }
    w->Write();
    const std::string bytes = ReadFileBytes(path);
    ExpectSame(VtkPly(bytes), ParsePly(bytes, "cow.ply", {}), "layout " + std::to_string(layout));
  }
}

TEST(OwnReaders, LegacyVtkInEveryLayoutGivesVtksPoints)
{
  for (bool floatPoints : { false, true })
    for (int version : { 42, 51 })
      for (bool binary : { false, true })
      {
        vtkNew<vtkPolyDataWriter> w;
        w->SetInputData(DecoratedCow(floatPoints));
        w->SetFileVersion(version);
        if (binary)
          w->SetFileTypeToBinary();
        w->WriteToOutputStringOn();
        w->Write();
        const std::string bytes = w->GetOutputStdString();
        const std::string what = std::string(floatPoints ? "float" : "double") + " v" +
                                 std::to_string(version) + (binary ? " binary" : " ascii");
        ExpectSame(VtkLegacy(bytes), ParseLegacyVtk(bytes, "cow.vtk", {}), what);
      }
}

TEST(OwnReaders, StlGivesVtksMergedPoints)
{
  auto cow = meshmark_test::LoadMesh(meshmark_test::DataPath("cow.off"));
  for (bool binary : { false, true })
  {
    const std::string path = TempPath(binary ? "cow-b.stl" : "cow-a.stl");
    vtkNew<vtkSTLWriter> w;
    w->SetInputData(cow);
    w->SetFileName(path.c_str());
    if (binary)
      w->SetFileTypeToBinary();
    else
      w->SetFileTypeToASCII();
    w->Write();
    vtkNew<vtkSTLReader> r;
    r->SetFileName(path.c_str());
    r->Update();
    const std::string bytes = ReadFileBytes(path);
    ExpectSame(r->GetOutput(), ParseStl(bytes, path, {}), path);
    // One byte short is truncation, not a smaller mesh.
    if (binary)
      EXPECT_THROW(ParseStl(bytes.substr(0, bytes.size() - 1), path, {}), InputError);
  }
}

TEST(OwnReaders, VtpPrePassAcceptsEveryLayoutVtkWrites)
{
  auto cow = DecoratedCow(false);
  int layouts = 0;
  for (int mode = 0; mode < 4; ++mode)
    for (int compressor = 0; compressor < 3; ++compressor)
      for (bool wide : { false, true })
      {
        vtkNew<vtkXMLPolyDataWriter> w;
        w->SetInputData(cow);
        w->WriteToOutputStringOn();
        if (mode == 0)
          w->SetDataModeToAscii();
        else if (mode == 1)
          w->SetDataModeToBinary();
        else
        {
          w->SetDataModeToAppended();
          w->SetEncodeAppendedData(mode == 3);
        }
        if (compressor == 0)
          w->SetCompressorTypeToNone();
        else if (compressor == 1)
          w->SetCompressorTypeToZLib();
        else
          w->SetCompressorTypeToLZ4();
        w->SetHeaderTypeToUInt32();
        if (wide)
          w->SetHeaderTypeToUInt64();
        ASSERT_TRUE(w->Write());
        const std::string bytes = w->GetOutputString();
        EXPECT_NO_THROW(CheckVtp(bytes, "cow.vtp", {}))
          << "mode " << mode << " compressor " << compressor << " wide " << wide;
        ++layouts;
        // A block count or size blown up in the first header is refused.
        if (mode == 2 && compressor == 1)
        {
          std::string bad = bytes;
          const std::size_t at = bad.find('_', bad.find("<AppendedData")) + 1;
          bad[at + 3] = '\x7f';
          EXPECT_THROW(CheckVtp(bad, "cow.vtp", {}), InputError);
        }
      }
  EXPECT_EQ(layouts, 24);
  ReadLimits small;
  small.max_vertices = 100;
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetInputData(cow);
  w->WriteToOutputStringOn();
  w->Write();
  EXPECT_THROW(CheckVtp(w->GetOutputString(), "cow.vtp", small), InputError);
}
