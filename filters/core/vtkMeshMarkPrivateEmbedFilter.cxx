// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkPrivateEmbedFilter.h"

#include "formats/safe_output.h"

vtkMeshMarkPrivateEmbedFilter::vtkMeshMarkPrivateEmbedFilter() = default;
vtkMeshMarkPrivateEmbedFilter::~vtkMeshMarkPrivateEmbedFilter() = default;

void vtkMeshMarkPrivateEmbedFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RecordFile: " << this->RecordFile << "\n";
}

void vtkMeshMarkPrivateEmbedFilter::KeepRecord(std::string text)
{
  this->RecordText = std::move(text);
  if (!this->RecordFile.empty())
    meshmark::WriteFileAtomically(
      this->RecordFile, this->RecordText, meshmark::FileAccess::OwnerOnly);
}
