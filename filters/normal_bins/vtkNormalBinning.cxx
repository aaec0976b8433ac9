// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkNormalBinning.h"

#include "domain_check.h"
#include "normal_bins_params.h"

#include "crypto/stage_key.h"

#include "mesh/array_names.h"

#include "geometry/mesh_geometry.h"
#include "normal_bins.h"
#include "normal_bins_watermark.h"
#include "polydata_access.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <cmath>

vtkStandardNewMacro(vtkNormalBinning);

vtkNormalBinning::vtkNormalBinning()
{
  this->SetNumberOfOutputPorts(2);
}
vtkNormalBinning::~vtkNormalBinning() = default;

void vtkNormalBinning::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Centres: " << this->Centres << "\n";
  os << indent << "Level: " << this->Level << "\n";
  os << indent << "NumberOfBins: " << this->NumberOfBins << "\n";
  os << indent << "RadiusDegrees: " << this->RadiusDegrees << "\n";
  os << indent << "SelectedBins: " << this->SelectedBins << "\n";
  os << indent << "PreferStableBins: " << this->PreferStableBins << "\n";
}

int vtkNormalBinning::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkNormalBinning::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec, 0);
  vtkPolyData* histogram = vtkPolyData::GetData(outVec, 1);
  if (!meshmark::CheckDomains(this,
        meshmark::normal_bins_params::NormalBinning(),
        { { "Centres", static_cast<double>(this->Centres) },
          { "NumberOfBins", static_cast<double>(this->NumberOfBins) },
          { "Level", static_cast<double>(this->Level) },
          { "RadiusDegrees", this->RadiusDegrees },
          { "SelectedBins", static_cast<double>(this->SelectedBins) } }))
    return 0;
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  std::vector<meshmark::Direction> centres;
  std::vector<std::size_t> selected;
  try
  {
    // The key orders the bins (and draws key centres); without one the
    // bins still show, none selected.
    this->Key.clear();
    if (this->KeyAvailable())
      this->ResolveKey();
    centres = meshmark::BinCentresFor(
      this->Centres, this->Level, static_cast<std::size_t>(this->NumberOfBins), this->Key);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  const auto radii = meshmark::BinRadii(centres, this->RadiusDegrees * M_PI / 180.0);
  // The bins the embedding would mark: the same eligibility and key order.
  meshmark::BinEligibility elig;
  elig.prefer_stable = this->PreferStableBins;
  const auto m = static_cast<std::size_t>(this->SelectedBins);
  const meshmark::NormalBinLayout layout =
    meshmark::MakeNormalBinLayoutFor(m, mesh.view(), centres, radii, false, false, elig);
  try
  {
    if (m > 0 && !this->Key.empty())
      selected = meshmark::SelectEligibleBins(this->Key, layout.eligible, m);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  std::vector<double> area;
  const std::vector<double> normals = meshmark::UnitFaceNormals(mesh.view(), &area);
  const auto bin = meshmark::AssignToBins(normals, centres, radii);

  output->ShallowCopy(input);
  vtkNew<vtkIntArray> binId;
  binId->SetName(meshmark::names::BinId);
  binId->SetNumberOfValues(static_cast<vtkIdType>(bin.size()));
  for (std::size_t f = 0; f < bin.size(); ++f)
    binId->SetValue(static_cast<vtkIdType>(f), bin[f]);
  output->GetCellData()->AddArray(binId);
  vtkNew<vtkDoubleArray> fc, fr;
  fc->SetName(meshmark::names::BinCentres);
  fc->SetNumberOfComponents(3);
  fr->SetName(meshmark::names::BinRadii);
  for (std::size_t b = 0; b < centres.size(); ++b)
  {
    fc->InsertNextTuple(centres[b].data());
    fr->InsertNextValue(radii[b]);
  }
  output->GetFieldData()->AddArray(fc);
  output->GetFieldData()->AddArray(fr);

  // The orientation histogram: an arrow per centre, its length the area.
  std::vector<double> binArea(centres.size(), 0.0);
  for (std::size_t f = 0; f < bin.size(); ++f)
    if (bin[f] >= 0)
      binArea[static_cast<std::size_t>(bin[f])] += area[f];
  std::vector<int> order(centres.size(), -1);
  for (std::size_t i = 0; i < selected.size(); ++i)
    order[selected[i]] = static_cast<int>(i);
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkDoubleArray> vec;
  vec->SetName(meshmark::names::BinArea);
  vec->SetNumberOfComponents(3);
  vtkNew<vtkIntArray> sel, eligible;
  sel->SetName(meshmark::names::BinSelectedOrder);
  eligible->SetName(meshmark::names::BinEligible);
  for (std::size_t b = 0; b < centres.size(); ++b)
  {
    const vtkIdType id = pts->InsertNextPoint(centres[b].data());
    verts->InsertNextCell(1, &id);
    const double v[3] = {
      centres[b][0] * binArea[b], centres[b][1] * binArea[b], centres[b][2] * binArea[b]
    };
    vec->InsertNextTuple(v);
    sel->InsertNextValue(order[b]);
    eligible->InsertNextValue(layout.eligible[b]);
  }
  histogram->SetPoints(pts);
  histogram->SetVerts(verts);
  histogram->GetPointData()->SetVectors(vec);
  histogram->GetPointData()->AddArray(sel);
  histogram->GetPointData()->AddArray(eligible);
  return 1;
}
