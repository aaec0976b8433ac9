// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkPrivateExtractFilter.h"

vtkMeshMarkPrivateExtractFilter::vtkMeshMarkPrivateExtractFilter() = default;
vtkMeshMarkPrivateExtractFilter::~vtkMeshMarkPrivateExtractFilter() = default;

void vtkMeshMarkPrivateExtractFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RecordFile: " << this->RecordFile << "\n";
}
