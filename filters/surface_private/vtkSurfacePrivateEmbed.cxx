// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkSurfacePrivateEmbed.h"

#include "method_domains.h"

#include "mesh/array_names.h"
#include "smp_parallel.h"

#include "formats/safe_output.h"
#include "surface_private.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkSurfacePrivateEmbed);

bool vtkSurfacePrivateEmbed::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Embed,
           { { "Replicas", static_cast<double>(this->Replicas) },
             { "Samples", static_cast<double>(this->Samples) } });
}

vtkSurfacePrivateEmbed::vtkSurfacePrivateEmbed()
{
  this->FollowDefaultStrength(nullptr);
}
vtkSurfacePrivateEmbed::~vtkSurfacePrivateEmbed() = default;

void vtkSurfacePrivateEmbed::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Replicas: " << this->Replicas << "\n";
  os << indent << "Samples: " << this->Samples << "\n";
}

vtkMeshMarkEmbedFilter::EmbedOutput vtkSurfacePrivateEmbed::EmbedBits(
  const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  const std::vector<unsigned char>& bits)
{
  using namespace meshmark;
  this->ForgetRecord();
  SurfacePrivateOptions o;
  o.strength = this->StrengthUsed;
  o.replicas = static_cast<std::size_t>(this->Replicas);
  o.samples = static_cast<std::size_t>(this->Samples);
  o.parallel = SMPParallelFor(1);
  const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
  SurfacePrivateEmbedResult r =
    SurfacePrivateEmbed(TriMeshView{ xyz.data(), nv, tri.data(), nf }, bits, this->Key, o);
  // The registration reference from the marked mesh (the copy handed out,
  // in the original's pose): an unattacked copy registers exactly.
  r.record.reference = MakeRegistrationReference(TriMeshView{ r.xyz.data(), nv, tri.data(), nf });
  this->KeepRecord(WriteSurfaceRecord(r.record, this->Key));
  EmbedOutput out;
  out.unreached_bits = static_cast<int>(r.unreadable_bits);
  out.xyz = std::move(r.xyz);
  out.vertex_bin = std::move(r.patch_of);
  out.region_array = names::SurfacePatch;
  out.extra_arrays.push_back({ names::SurfaceBump, std::move(r.bump) });
  return out;
}
