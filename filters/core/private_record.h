// SPDX-License-Identifier: GPL-3.0-or-later
// vtkMeshMarkPrivateExtractFilter::ReadRecord, for the private methods'
// extraction filters' .cxx files (not installed, not wrapped: it needs the
// kernels' owner_record.h).
#pragma once

#include "records/owner_record.h"
#include "vtkMeshMarkPrivateExtractFilter.h"

template<class ParseFn, class StrengthFn>
auto vtkMeshMarkPrivateExtractFilter::ReadRecord(std::size_t& nbits,
  ParseFn parse,
  StrengthFn strength)
{
  auto record = meshmark::ReadOwnerRecord(this->RecordFile, this->GetMethodName(), parse);
  nbits = meshmark::RecordBits(nbits, record.bits);
  if (this->StrengthUsed == 0)
    this->StrengthUsed = strength(record);
  return record;
}
