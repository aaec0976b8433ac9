// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkExtractFilter.h"

#include "method_domains.h"

#include "crypto/detection.h"
#include "crypto/payload_codec.h"
#include "description/method_description.h"
#include "geometry/mesh_geometry.h"
#include "geometry/registration.h"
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

vtkMeshMarkExtractFilter::vtkMeshMarkExtractFilter() = default;
vtkMeshMarkExtractFilter::~vtkMeshMarkExtractFilter() = default;

std::vector<double> vtkMeshMarkExtractFilter::RegisterSuspect(const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  const meshmark::RegistrationReference& reference)
{
  const meshmark::RegistrationResult reg = meshmark::RegisterToReference(
    meshmark::TriMeshView{ xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3 }, reference);
  this->Registered = true;
  this->RegistrationMatrix = reg.matrix;
  this->RegistrationResidual = reg.residual;
  this->RegistrationInliers = reg.inlier_fraction;
  this->RegistrationScale = reg.scale;
  std::vector<double> p = xyz;
  meshmark::ApplyAffine(reg.matrix, p);
  return p;
}

namespace
{
void AddRegistrationFields(vtkFieldData* fd,
  double residual,
  double inliers,
  double scale,
  const std::array<double, 16>& matrix)
{
  meshmark::AddFieldValue(fd, meshmark::names::RegistrationResidualPercent, 100 * residual);
  meshmark::AddFieldValue(fd, meshmark::names::RegistrationInlierFraction, inliers);
  meshmark::AddFieldValue(fd, meshmark::names::RegistrationScale, scale);
  vtkNew<vtkDoubleArray> m;
  m->SetName(meshmark::names::RegistrationMatrix);
  m->SetNumberOfComponents(16);
  m->InsertNextTuple(matrix.data());
  fd->AddArray(m);
}
} // namespace

void vtkMeshMarkExtractFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfBits: " << this->NumberOfBits << "\n";
  os << indent << "ExpectedPayloadHex: " << this->ExpectedPayloadHex << "\n";
  os << indent << "FalseAlarm: " << this->FalseAlarm << "\n";
}

bool vtkMeshMarkExtractFilter::CheckProperties()
{
  // Strength 0 stands for the method's default, or the record's
  // (vtkMeshMarkMethodFilter).
  std::vector<meshmark::PropertyValue> v = {
    { "NumberOfBits", static_cast<double>(this->NumberOfBits) }, { "FalseAlarm", this->FalseAlarm }
  };
  if (this->Strength != 0)
    v.push_back({ "Strength", this->Strength });
  return meshmark::CheckMethodDomains(this, meshmark::ParamUse::Extract, v);
}

int vtkMeshMarkExtractFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (!this->Superclass::FillInputPortInformation(port, info))
    return 0;
  meshmark::AcceptSurfaces(info);
  return 1;
}

int vtkMeshMarkExtractFilter::RequestData(vtkInformation*,
  vtkInformationVector** inVec,
  vtkInformationVector* outVec)
{
  vtkSmartPointer<vtkPolyData> inputSurface;
  vtkPolyData* input = meshmark::InputSurface(this, inVec[0], inputSurface);
  if (!input)
    return 0;
  vtkPolyData* output = vtkPolyData::GetData(outVec);
  this->Bits.clear();
  this->Payload.clear();
  this->SoftReadings.clear();
  this->DecodedOk = false;
  this->Compared = this->PayloadOk = false;
  this->Ber = this->Correlation = 0;
  this->PValue = 1;
  this->Detected = false;
  this->DetectionTest = "none";
  this->AgreeingBits = 0;
  this->Registered = false;
  this->RegistrationResidual = this->RegistrationInliers = 0;
  this->RegistrationScale = 1;
  this->RegistrationMatrix = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  this->FailureKind = 0;
  if (!this->CheckProperties())
    return 0;
  meshmark::TriMesh mesh;
  if (!meshmark::InputTriangles(this, input, mesh))
    return 0;
  ExtractOutput res;
  meshmark::ExtractedPayload p;
  meshmark::PayloadComparison cmp;
  meshmark::Detection det;
  try
  {
    this->ResolveKey();
    const meshmark::MethodDescription& method = meshmark::GetMethod(this->GetMethodName());
    // A private method's strength and N default to its record's (the
    // method resolves them); a blind one's to the description's.
    this->StrengthUsed =
      !method.blind && this->Strength == 0 ? 0 : method.ResolveStrength(this->Strength);
    if (method.blind && this->NumberOfBits == 0)
      throw std::invalid_argument("give the number of bits N (blind extraction)");
    res = this->ExtractBits(mesh.xyz, mesh.tri, static_cast<std::size_t>(this->NumberOfBits));
    p = meshmark::InterpretSoftBits(this->Key, res.soft, this->ErrorCorrection);
    if (!this->ExpectedPayloadHex.empty())
    {
      try
      {
        cmp = meshmark::CompareWithExpected(p, this->ExpectedPayloadHex, this->ErrorCorrection);
      }
      catch (const std::invalid_argument& e)
      {
        throw std::invalid_argument(std::string("expected payload: ") + e.what());
      }
      this->Compared = true;
    }
    det = meshmark::Detect(
      this->Key, p, this->ExpectedPayloadHex, this->ErrorCorrection, this->FalseAlarm);
  }
  catch (const std::exception& e)
  {
    this->FailureKind = FailureKindOf(e);
    vtkErrorMacro(<< this->GetMethodName() << ": " << e.what());
    return 0;
  }
  this->Ber = cmp.ber;
  this->Correlation = cmp.correlation;
  this->PayloadOk = cmp.payload_ok;
  this->Bits = meshmark::BitsToString(p.bits);
  this->SoftReadings.push_back(p.soft);
  for (const auto& alt : res.alternatives)
    this->SoftReadings.push_back(meshmark::InterpretSoftBits(this->Key, alt, false).soft);
  this->Payload = meshmark::BitsToHex(p.payload);
  this->DecodedOk = p.decoded_ok;
  this->Message.clear();
  this->HasMessage = meshmark::BitsToMessage(p.payload, this->Message);
  this->PValue = det.p_value;
  this->Detected = det.detected;
  this->DetectionTest = det.test;
  this->AgreeingBits = static_cast<int>(det.agree);

  output->ShallowCopy(input);
  vtkNew<vtkIntArray> bin;
  bin->SetName(res.region_array.empty() ? meshmark::names::BinId : res.region_array.c_str());
  bin->SetNumberOfValues(input->GetNumberOfPoints());
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    const std::size_t k = static_cast<std::size_t>(i);
    bin->SetValue(i, k < res.vertex_bin.size() ? res.vertex_bin[k] : -1);
  }
  output->GetPointData()->AddArray(bin);
  meshmark::AddPointArrays(output, res.extra_arrays);
  meshmark::AddCellArrays(output, res.cell_arrays);
  vtkFieldData* fd = output->GetFieldData();
  meshmark::AddFieldText(fd, meshmark::names::ExtractedBits, this->Bits);
  vtkNew<vtkDoubleArray> soft;
  soft->SetName(meshmark::names::ExtractedSoft);
  for (double s : this->GetSoft())
    soft->InsertNextValue(s);
  fd->AddArray(soft);
  meshmark::AddFieldText(fd, meshmark::names::ExtractedPayload, this->Payload);
  if (this->HasMessage)
    meshmark::AddFieldText(fd, meshmark::names::ExtractedMessage, this->Message);
  if (this->ErrorCorrection)
    meshmark::AddFieldInt(fd, meshmark::names::ExtractedDecodedOk, this->DecodedOk ? 1 : 0);
  meshmark::AddFieldValue(fd, meshmark::names::DetectionPValue, this->PValue);
  meshmark::AddFieldInt(fd, meshmark::names::Detected, this->Detected ? 1 : 0);
  if (this->Registered)
    AddRegistrationFields(fd,
      this->RegistrationResidual,
      this->RegistrationInliers,
      this->RegistrationScale,
      this->RegistrationMatrix);
  for (const ExtraResult& e : this->GetExtraResults())
    meshmark::AddFieldValue(fd, e.field.c_str(), e.value);
  if (this->Compared)
  {
    meshmark::AddFieldValue(fd, meshmark::names::ExtractedBer, this->Ber);
    meshmark::AddFieldValue(fd, meshmark::names::ExtractedCorrelation, this->Correlation);
    meshmark::AddFieldInt(fd, meshmark::names::ExtractedPayloadOk, this->PayloadOk ? 1 : 0);
  }
  return 1;
}
