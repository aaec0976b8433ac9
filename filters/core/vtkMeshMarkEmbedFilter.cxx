// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkEmbedFilter.h"

#include "method_domains.h"

#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "mesh/array_names.h"
#include "polydata_access.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"

#include <cmath>

vtkMeshMarkEmbedFilter::vtkMeshMarkEmbedFilter()
{
  this->SetNumberOfOutputPorts(2);
}

vtkMeshMarkEmbedFilter::~vtkMeshMarkEmbedFilter() = default;

void vtkMeshMarkEmbedFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PayloadHex: " << this->PayloadHex << "\n";
  os << indent << "NumberOfBits: " << this->NumberOfBits << "\n";
  os << indent << "Diagnostics: " << this->Diagnostics << "\n";
}

bool vtkMeshMarkEmbedFilter::CheckProperties()
{
  // Strength 0 stands for the method's default (vtkMeshMarkMethodFilter).
  std::vector<meshmark::PropertyValue> v = { { "NumberOfBits",
    static_cast<double>(this->NumberOfBits) } };
  if (this->Strength != 0)
    v.push_back({ "Strength", this->Strength });
  return meshmark::CheckMethodDomains(this, meshmark::ParamUse::Embed, v);
}

int vtkMeshMarkEmbedFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkMeshMarkEmbedFilter::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec, 0);
  vtkPolyData* diag = vtkPolyData::GetData(outVec, 1);
  this->FailureKind = 0;
  if (!this->CheckProperties())
    return 0;
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  EmbedOutput res;
  this->UnreachedBits = 0;
  try
  {
    this->ResolveKey();
    this->StrengthUsed = meshmark::GetMethod(this->GetMethodName()).ResolveStrength(this->Strength);
    const meshmark::Bits bits = meshmark::PrepareEmbeddedBits(this->Key,
      this->PayloadHex,
      static_cast<std::size_t>(this->NumberOfBits),
      this->ErrorCorrection);
    this->UpdateProgress(0.1);
    res = this->EmbedBits(mesh.xyz, mesh.tri, bits);
  }
  catch (const std::exception& e)
  {
    this->FailureKind = FailureKindOf(e);
    vtkErrorMacro(<< this->GetMethodName() << ": " << e.what());
    return 0;
  }
  this->UnreachedBits = res.unreached_bits;
  this->UpdateProgress(0.9);
  meshmark::CopyWithPoints(input, res.xyz, output);

  if (this->Diagnostics && diag)
  {
    meshmark::CopyWithPoints(input, res.xyz, diag);
    const vtkIdType n = input->GetNumberOfPoints();
    vtkNew<vtkIntArray> bin;
    bin->SetName(res.region_array.empty() ? meshmark::names::BinId : res.region_array.c_str());
    bin->SetNumberOfValues(n);
    vtkNew<vtkDoubleArray> disp, mag;
    disp->SetName(meshmark::names::Displacement);
    disp->SetNumberOfComponents(3);
    disp->SetNumberOfTuples(n);
    mag->SetName(meshmark::names::DisplacementMagnitude);
    mag->SetNumberOfValues(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      const std::size_t k = static_cast<std::size_t>(i);
      bin->SetValue(i, k < res.vertex_bin.size() ? res.vertex_bin[k] : -1);
      double d[3], s = 0;
      for (int c = 0; c < 3; ++c)
      {
        d[c] = res.xyz[3 * k + c] - mesh.xyz[3 * k + c];
        s += d[c] * d[c];
      }
      disp->SetTuple(i, d);
      mag->SetValue(i, std::sqrt(s));
    }
    diag->GetPointData()->AddArray(bin);
    diag->GetPointData()->AddArray(disp);
    diag->GetPointData()->AddArray(mag);
    meshmark::AddPointArrays(diag, res.extra_arrays);
    meshmark::AddCellArrays(diag, res.cell_arrays);
    diag->GetPointData()->SetActiveScalars(meshmark::names::DisplacementMagnitude);
    meshmark::AddFieldText(diag->GetFieldData(), meshmark::names::Method, this->GetMethodName());
    meshmark::AddFieldInt(diag->GetFieldData(), meshmark::names::NumberOfBits, this->NumberOfBits);
    meshmark::AddFieldValue(diag->GetFieldData(), meshmark::names::Strength, this->StrengthUsed);
  }
  this->UpdateProgress(1.0);
  return 1;
}
