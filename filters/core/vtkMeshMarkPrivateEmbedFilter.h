// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkPrivateEmbedFilter
 * @brief The embedding stage of a private method: an embedding that also
 * writes the owner's record, which the extraction needs.
 *
 * What the private methods (geodesic-private, normal-bins,
 * surface-private) share: the record of the last run, kept as text
 * (GetRecordText: authenticated, never the key) and, when RecordFile is
 * set, written atomically, readable by its owner alone (0600).
 */
#pragma once

#include "MeshMarkCoreModule.h"
#include "vtkMeshMarkEmbedFilter.h"

#include <string>

class MESHMARKCORE_EXPORT vtkMeshMarkPrivateEmbedFilter : public vtkMeshMarkEmbedFilter
{
public:
  vtkTypeMacro(vtkMeshMarkPrivateEmbedFilter, vtkMeshMarkEmbedFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Write the owner's record here (atomically, 0600). Default: none.
  vtkSetStdStringFromCharMacro(RecordFile);
  vtkGetCharFromStdStringMacro(RecordFile);
#ifndef __VTK_WRAP__
  /// The record of the last run (JSON text, authenticated).
  const std::string& GetRecordText() const
  {
    return this->RecordText;
  }
#endif

protected:
  vtkMeshMarkPrivateEmbedFilter();
  ~vtkMeshMarkPrivateEmbedFilter() override;
#ifndef __VTK_WRAP__
  /// For EmbedBits: no record until this run makes one.
  void ForgetRecord()
  {
    this->RecordText.clear();
  }
  /// For EmbedBits: the run's record (signed text), kept and written to
  /// RecordFile if set. Throws OutputError when it cannot be written.
  void KeepRecord(std::string text);
#endif

private:
  vtkMeshMarkPrivateEmbedFilter(const vtkMeshMarkPrivateEmbedFilter&) = delete;
  void operator=(const vtkMeshMarkPrivateEmbedFilter&) = delete;
  std::string RecordFile, RecordText;
};
