// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkMethodFilter.h"

#include "formats/safe_output.h"
#include "mesh/mesh_types.h"

#include "crypto/stage_key.h"
#include "description/method_description.h"

vtkMeshMarkMethodFilter::vtkMeshMarkMethodFilter() = default;
vtkMeshMarkMethodFilter::~vtkMeshMarkMethodFilter() = default;

void vtkMeshMarkMethodFilter::FollowDefaultStrength(const char* previous)
{
  const double now = meshmark::GetMethod(this->GetMethodName()).default_strength;
  if (!previous || this->Strength == meshmark::GetMethod(previous).default_strength)
    this->Strength = now;
}

void vtkMeshMarkMethodFilter::ChangeVariant(int& variant, int value, int max_variant)
{
  value = value < 0 ? 0 : value > max_variant ? max_variant : value;
  if (value == variant)
    return;
  const std::string before = this->GetMethodName();
  variant = value;
  this->FollowDefaultStrength(before.c_str());
  this->Modified();
}

void vtkMeshMarkMethodFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ErrorCorrection: " << this->ErrorCorrection << "\n";
  os << indent << "Strength: " << this->Strength << " (0: the method's default)\n";
  os << indent << "StrengthUsed: " << this->StrengthUsed << "\n";
}

int vtkMeshMarkMethodFilter::FailureKindOf(const std::exception& e)
{
  if (dynamic_cast<const meshmark::OutputError*>(&e))
    return 4;
  if (dynamic_cast<const meshmark::InputError*>(&e))
    return 3;
  return 0;
}
