// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkChoEmbed.h"

#include "method_domains.h"

#include "cho_vertex_norm.h"

#include "vtkObjectFactory.h"

#include "smp_parallel.h"
#include <string>

vtkStandardNewMacro(vtkChoEmbed);

bool vtkChoEmbed::CheckProperties()
{
  return this->Superclass::CheckProperties() &&
         meshmark::CheckMethodDomains(this,
           meshmark::ParamUse::Embed,
           { { "MaxPasses", static_cast<double>(this->MaxPasses) } });
}

vtkChoEmbed::vtkChoEmbed()
{
  this->FollowDefaultStrength(nullptr);
}

void vtkChoEmbed::SetVariant(int variant)
{
  this->ChangeVariant(this->Variant, variant);
}
vtkChoEmbed::~vtkChoEmbed() = default;

const char* vtkChoEmbed::GetMethodName()
{
  return this->Variant == MEAN ? "cho-mean" : "cho-var";
}

void vtkChoEmbed::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Variant: " << (this->Variant == MEAN ? "Mean" : "Variance") << "\n";
  os << indent << "AreaWeighted: " << this->AreaWeighted << "\n";
  os << indent << "MaxPasses: " << this->MaxPasses << "\n";
}

vtkMeshMarkEmbedFilter::EmbedOutput vtkChoEmbed::EmbedBits(const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  const std::vector<unsigned char>& bits)
{
  meshmark::ChoOptions o;
  o.variant = this->Variant == MEAN ? meshmark::ChoVariant::Mean : meshmark::ChoVariant::Variance;
  o.strength = this->StrengthUsed;
  o.area_weighted = this->AreaWeighted;
  o.max_passes = this->MaxPasses;
  const meshmark::TriMeshView view{ xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3 };
  const auto assignment = meshmark::ChoBinAssignment(this->Key, bits.size());
  // Bins are independent, so they may run on any number of threads; each
  // bin's arithmetic is sequential, so the result does not depend on it.
  const meshmark::ParallelFor parallel = meshmark::SMPParallelFor(1);
  meshmark::ChoEmbedResult r = meshmark::ChoEmbed(view, bits, assignment, o, parallel);
  if (r.bins_unreached > 0)
    vtkWarningMacro(<< r.bins_unreached << " of " << bits.size()
                    << " bins could not reach the target statistic (too few vertices)");
  EmbedOutput out;
  out.xyz = std::move(r.xyz);
  out.vertex_bin = std::move(r.vertex_bin);
  out.unreached_bits = static_cast<int>(r.bins_unreached);
  return out;
}
