// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkGeodesicPrivateExtract.h"

#include "MeshMarkArrayNames.h"

#include "geodesic_private.h"
#include "mesh_formats.h"
#include "mesh_geometry.h"
#include "registration.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkGeodesicPrivateExtract);

vtkGeodesicPrivateExtract::vtkGeodesicPrivateExtract()
{
  this->NumberOfBits = 0; // the record's
}
vtkGeodesicPrivateExtract::~vtkGeodesicPrivateExtract() = default;

void vtkGeodesicPrivateExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RecordFile: " << this->RecordFile << "\n";
  os << indent << "MaxSourceOffsetPercent: " << this->MaxSourceOffsetPercent << "\n";
}

vtkMeshMarkExtractFilter::ExtractOutput vtkGeodesicPrivateExtract::ExtractBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  std::size_t nbits)
{
  using namespace meshmark;
  if (this->RecordFile.empty())
    throw std::invalid_argument(
      "geodesic-private extraction needs the owner's record (--record FILE)");
  std::string text;
  try
  {
    text = ReadFileBytes(this->RecordFile);
  }
  catch (const InputError& e)
  {
    throw InputError(std::string("record ") + e.what());
  }
  GeodesicPrivateRecord rec;
  try
  {
    rec = ReadGeodesicRecord(text, this->Key);
  }
  catch (const InputError& e)
  {
    throw InputError(this->RecordFile + ": " + e.what());
  }
  if (nbits == 0)
    nbits = rec.bits;
  if (rec.bits != nbits)
    throw std::invalid_argument("the record is for " + std::to_string(rec.bits) + " bits, " +
                                std::to_string(nbits) + " asked for (--bits)");
  if (this->StrengthUsed == 0)
    this->StrengthUsed = rec.strength;
  const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
  const RegistrationResult reg =
    RegisterToReference(TriMeshView{ xyz.data(), nv, tri.data(), nf }, rec.reference);
  this->RegistrationResidual = reg.residual;
  this->RegistrationInliers = reg.inlier_fraction;
  std::vector<double> p = xyz;
  ApplyAffine(reg.matrix, p);
  GeodesicOptions o;
  o.statistic = HistogramStatistic::Variance;
  o.strength = this->StrengthUsed;
  o.trim = rec.trim;
  const GeodesicPrivateReading r = GeodesicPrivateRead(TriMeshView{ p.data(), nv, tri.data(), nf },
    rec,
    GeodesicStripAssignment(this->Key, nbits),
    o,
    this->MaxSourceOffsetPercent / 100 * rec.reference.diagonal);
  this->RegionsRead = static_cast<int>(r.regions_read);
  if (r.regions_read == 0)
    vtkWarningMacro(<< "no recorded source lies on the suspect's surface (cropped away, or "
                       "another model): every bit reads 0");
  ExtractOutput out;
  out.soft = r.soft;
  out.vertex_bin = r.strip_of;
  out.region_array = names::StripId;
  std::vector<double> region(r.region_of.begin(), r.region_of.end());
  out.extra_arrays.push_back({ names::GeodesicRegion, std::move(region) });
  return out;
}
