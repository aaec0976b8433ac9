// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkPrivateExtractFilter
 * @brief The extraction stage of a private method: reads the suspect with
 * the owner's record (RecordFile), registered onto the original's pose.
 *
 * What the private methods share: the record file, read and authenticated
 * by the method's parser (owner_record.h: the MAC over the file's bytes
 * first), N taken from it (RecordBits), the soft values' scale from it
 * when no strength is given, and the registration of the suspect
 * (RegisterSuspect, vtkMeshMarkExtractFilter).
 */
#pragma once

#include "MeshMarkCoreModule.h"
#include "vtkMeshMarkExtractFilter.h"

#include <string>

class MESHMARKCORE_EXPORT vtkMeshMarkPrivateExtractFilter : public vtkMeshMarkExtractFilter
{
public:
  vtkTypeMacro(vtkMeshMarkPrivateExtractFilter, vtkMeshMarkExtractFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The owner's record written by the embedding (required).
  vtkSetStdStringFromCharMacro(RecordFile);
  vtkGetCharFromStdStringMacro(RecordFile);

protected:
  vtkMeshMarkPrivateExtractFilter();
  ~vtkMeshMarkPrivateExtractFilter() override;
#ifndef __VTK_WRAP__
  /// For ExtractBits: the record at RecordFile parsed and authenticated by
  /// parse(text) (its InputError names the file), nbits made the record's
  /// (RecordBits), and the strength the record's when none was given
  /// (strength(record) gives it). Defined in private_record.h.
  template<class ParseFn, class StrengthFn>
  auto ReadRecord(std::size_t& nbits, ParseFn parse, StrengthFn strength);
#endif

private:
  vtkMeshMarkPrivateExtractFilter(const vtkMeshMarkPrivateExtractFilter&) = delete;
  void operator=(const vtkMeshMarkPrivateExtractFilter&) = delete;
  std::string RecordFile;
};
