// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkKeyedAlgorithm.h"

#include "crypto/stage_key.h"

vtkMeshMarkKeyedAlgorithm::vtkMeshMarkKeyedAlgorithm() = default;
vtkMeshMarkKeyedAlgorithm::~vtkMeshMarkKeyedAlgorithm() = default;

void vtkMeshMarkKeyedAlgorithm::SetKeyText(const char* key)
{
  this->SetKeyBytes(key ? key : "");
}

void vtkMeshMarkKeyedAlgorithm::SetKeyBytes(const std::string& key)
{
  if (key != this->KeyBytes)
  {
    this->KeyBytes = key;
    this->Modified();
  }
}

void vtkMeshMarkKeyedAlgorithm::ResolveKey()
{
  this->Key = meshmark::ResolveStageKey(this->KeyBytes, this->KeyFile);
}

bool vtkMeshMarkKeyedAlgorithm::KeyAvailable() const
{
  return meshmark::StageKeyAvailable(this->KeyBytes, this->KeyFile);
}

void vtkMeshMarkKeyedAlgorithm::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Key: " << (this->KeyBytes.empty() ? "not set" : "set, not shown")
     << "; KeyFile: " << this->KeyFile << "\n";
}
