// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkPrivateEmbedFilter.h"

#include "formats/safe_output.h"

vtkMeshMarkPrivateEmbedFilter::vtkMeshMarkPrivateEmbedFilter() = default;
vtkMeshMarkPrivateEmbedFilter::~vtkMeshMarkPrivateEmbedFilter() = default;

void vtkMeshMarkPrivateEmbedFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RecordFile: " << this->RecordFile << "\n";
  os << indent << "RecordInMemory: " << this->RecordInMemory << "\n";
}

int vtkMeshMarkPrivateEmbedFilter::RequestData(vtkInformation* request,
  vtkInformationVector** inputs,
  vtkInformationVector* outputs)
{
  if (this->RecordFile.empty() && !this->RecordInMemory)
  {
    this->RecordText.clear();
    vtkErrorMacro(<< this->GetMethodName()
                  << ": no RecordFile: the owner's record, which every later extraction of "
                     "this copy needs, would be lost (set RecordFile)");
    return 0;
  }
  return this->Superclass::RequestData(request, inputs, outputs);
}

void vtkMeshMarkPrivateEmbedFilter::KeepRecord(std::string text)
{
  this->RecordText = std::move(text);
  if (!this->RecordFile.empty())
    meshmark::WriteFileAtomically(
      this->RecordFile, this->RecordText, meshmark::FileAccess::OwnerOnly);
}
