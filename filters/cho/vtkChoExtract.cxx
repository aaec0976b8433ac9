// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkChoExtract.h"

#include "cho_vertex_norm.h"

#include "vtkObjectFactory.h"

#include <string>

vtkStandardNewMacro(vtkChoExtract);

vtkChoExtract::vtkChoExtract()
{
  this->FollowDefaultStrength(nullptr);
}

void vtkChoExtract::SetVariant(int variant)
{
  this->ChangeVariant(this->Variant, variant);
}
vtkChoExtract::~vtkChoExtract() = default;

const char* vtkChoExtract::GetMethodName()
{
  return this->Variant == 0 ? "cho-mean" : "cho-var";
}

void vtkChoExtract::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Variant: " << (this->Variant == 0 ? "Mean" : "Variance") << "\n";
  os << indent << "AreaWeighted: " << this->AreaWeighted << "\n";
}

vtkMeshMarkExtractFilter::ExtractOutput vtkChoExtract::ExtractBits(const std::vector<double>& xyz,
  const std::vector<std::int64_t>& tri,
  std::size_t nbits)
{
  meshmark::ChoOptions o;
  o.variant = this->Variant == 0 ? meshmark::ChoVariant::Mean : meshmark::ChoVariant::Variance;
  o.strength = this->StrengthUsed;
  o.area_weighted = this->AreaWeighted;
  const meshmark::TriMeshView view{ xyz.data(), xyz.size() / 3, tri.data(), tri.size() / 3 };
  meshmark::ChoExtractResult r =
    meshmark::ChoExtract(view, meshmark::ChoBinAssignment(this->Key, nbits), o);
  ExtractOutput out;
  out.soft = std::move(r.soft);
  out.vertex_bin = std::move(r.vertex_bin);
  return out;
}
