// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSurfacePrivateExtract.h"

#include "MeshMarkArrayNames.h"
#include "MeshMarkParallel.h"

#include "mesh_geometry.h"
#include "owner_record.h"
#include "registration.h"
#include "surface_private.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkSurfacePrivateExtract);

vtkSurfacePrivateExtract::vtkSurfacePrivateExtract()
{
  this->NumberOfBits = 0; // the record's
}
vtkSurfacePrivateExtract::~vtkSurfacePrivateExtract() = default;

void vtkSurfacePrivateExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RecordFile: " << this->RecordFile << "\n";
  os << indent << "MaxOffsetPercent: " << this->MaxOffsetPercent << "\n";
}

void vtkSurfacePrivateExtract::AddResultFields(vtkFieldData* fd)
{
  for (const auto& [name, value] :
    { std::pair<const char*, double>{ meshmark::names::SurfacePatchesRead, this->PatchesRead },
      std::pair<const char*, double>{ meshmark::names::SurfaceSamplesMet, this->SamplesMet } })
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    fd->AddArray(a);
  }
}

vtkMeshMarkExtractFilter::ExtractOutput vtkSurfacePrivateExtract::ExtractBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  std::size_t nbits)
{
  using namespace meshmark;
  const SurfacePrivateRecord rec = ReadOwnerRecord(this->RecordFile,
    "surface-private",
    [&](const std::string& text) { return ReadSurfaceRecord(text, this->Key); });
  nbits = RecordBits(nbits, rec.bits);
  if (this->StrengthUsed == 0)
    this->StrengthUsed = rec.strength;
  const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
  std::vector<double> p = this->RegisterSuspect(xyz, tri, rec.reference);
  const SurfacePrivateReading r = SurfacePrivateRead(TriMeshView{ p.data(), nv, tri.data(), nf },
    rec,
    this->Key,
    this->MaxOffsetPercent / 100 * rec.reference.diagonal,
    SMPParallelFor(1));
  this->PatchesRead = static_cast<int>(r.patches_read);
  this->SamplesMet = static_cast<double>(r.samples_met);
  if (r.patches_read == 0)
    vtkWarningMacro(<< "no recorded sample meets the suspect's surface (cropped away, or "
                       "another model): every bit reads 0");
  ExtractOutput out;
  out.soft = r.soft;
  out.vertex_bin = r.patch_of;
  out.region_array = names::SurfacePatch;
  return out;
}
