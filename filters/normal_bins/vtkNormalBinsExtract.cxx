// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkNormalBinsExtract.h"

#include "method_domains.h"

#include "formats/mesh_formats.h"
#include "geometry/mesh_geometry.h"
#include "geometry/normal_orientation.h"
#include "mesh/array_names.h"
#include "normal_bins_record.h"
#include "private_record.h"
#include "records/owner_record.h"

#include "vtkObjectFactory.h"

#include <sstream>
#include <stdexcept>

vtkStandardNewMacro(vtkNormalBinsExtract);

bool vtkNormalBinsExtract::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Extract,
           { { "MaxResidualPercent", static_cast<double>(this->MaxResidualPercent) },
             { "MinInliers", static_cast<double>(this->MinInliers) } });
}

vtkNormalBinsExtract::vtkNormalBinsExtract()
{
  this->NumberOfBits = 0; // the record's
}
vtkNormalBinsExtract::~vtkNormalBinsExtract() = default;

const char* vtkNormalBinsExtract::GetMethodName()
{
  return "normal-bins";
}

void vtkNormalBinsExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaxResidualPercent: " << this->MaxResidualPercent << "\n";
  os << indent << "MinInliers: " << this->MinInliers << "\n";
  os << indent << "SkipRegistration: " << this->SkipRegistration << "\n";
}

vtkMeshMarkExtractFilter::ExtractOutput vtkNormalBinsExtract::ExtractBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  std::size_t nbits)
{
  using namespace meshmark;
  const NormalBinRecord rec = this->ReadRecord(
    nbits,
    [&](const std::string& text) { return ReadNormalBinRecord(text, this->Key); },
    [](const NormalBinRecord& r) { return r.options.delta_max; });
  const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
  std::vector<double> p = xyz;
  if (!this->SkipRegistration)
  {
    p = this->RegisterSuspect(xyz, tri, rec.reference);
    const double residual = this->GetRegistrationResidual();
    const double inliers = this->GetRegistrationInliers();
    const bool anyCopy = this->MaxResidualPercent >= 100;
    if (!anyCopy && (100 * residual > this->MaxResidualPercent || inliers < this->MinInliers))
    {
      std::ostringstream m;
      m << "the mesh does not match the record: registration residual " << 100 * residual
        << " % of the diagonal (threshold " << this->MaxResidualPercent << " %), " << 100 * inliers
        << " % of the reference points on its surface";
      throw InputError(m.str());
    }
  }
  const TriMeshView view{ p.data(), nv, tri.data(), nf };
  const OrientationResult orient = OrientByConnectivity(view);
  const TriMeshView oriented{ p.data(), nv, orient.tri.data(), nf };
  const std::vector<std::size_t> selected =
    SelectEligibleBins(this->Key, rec.layout.eligible, nbits);
  const double deltaMax = this->StrengthUsed;
  NormalBinReading r = NormalBinRead(oriented, rec.layout, selected, deltaMax);
  ExtractOutput out;
  out.soft = std::move(r.soft);
  out.cell_arrays = FaceBinArrays(r.face_bin, selected, rec.layout.centres.size());
  return out;
}
