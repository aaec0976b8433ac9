// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkPrivateEmbedFilter
 * @brief The embedding stage of a private method: an embedding that also
 * writes the owner's record, which the extraction needs.
 *
 * What the private methods (geodesic-private, normal-bins,
 * surface-private) share: the record of the last run, kept as text
 * (GetRecordText: authenticated, never the key) and written atomically to
 * RecordFile, readable by its owner alone (0600). An embedding without a
 * RecordFile fails (the record, which every later extraction needs, would
 * be lost), unless a C++ caller that takes GetRecordText says so with
 * RecordInMemory.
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

  /// Write the owner's record here (atomically, 0600). Required, unless
  /// RecordInMemory.
  vtkSetStdStringFromCharMacro(RecordFile);
  vtkGetCharFromStdStringMacro(RecordFile);
  /// Keep the record in memory only (GetRecordText), for a C++ caller
  /// that stores it itself: no RecordFile needed. Default: off.
  vtkSetMacro(RecordInMemory, bool);
  vtkGetMacro(RecordInMemory, bool);
  vtkBooleanMacro(RecordInMemory, bool);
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
  /// Refuses to run without a place for the record (above).
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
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
  bool RecordInMemory = false;
};
