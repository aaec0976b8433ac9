// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkKeyedAlgorithm
 * @brief Base of every stage that takes the secret key: the key file, the
 * key bytes or text, MESHMARK_KEY, resolved once when the stage runs
 * (stage_key.h). The key is never printed.
 */
#pragma once

#include "MeshMarkCoreModule.h"
#include "vtkPolyDataAlgorithm.h"

#include <string>

class MESHMARKCORE_EXPORT vtkMeshMarkKeyedAlgorithm : public vtkPolyDataAlgorithm
{
public:
  vtkTypeMacro(vtkMeshMarkKeyedAlgorithm, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The secret key: a key file whose bytes are the key (one trailing
  /// newline stripped, as the command reads --key-file; read when the stage
  /// runs, so that a state file saves only its name), else the bytes set
  /// (SetKeyBytes, from C++), else MESHMARK_KEY. Default: none (an error
  /// at run time where the stage needs one).
  vtkSetStdStringFromCharMacro(KeyFile);
  vtkGetCharFromStdStringMacro(KeyFile);
  /// The key as text (kept for scripts; prefer KeyFile, a text key would be
  /// saved in a state file).
  void SetKeyText(const char* key);
#ifndef __VTK_WRAP__
  /// The key as raw bytes (may hold any byte).
  void SetKeyBytes(const std::string& key);
#endif

protected:
  vtkMeshMarkKeyedAlgorithm();
  ~vtkMeshMarkKeyedAlgorithm() override;

  /// Key = the key bytes, the key file's or MESHMARK_KEY's; throws
  /// meshmark::InputError (unreadable key file) or std::invalid_argument
  /// (no key at all).
  void ResolveKey();
  /// Whether any source of a key is there.
  bool KeyAvailable() const;

  std::string KeyBytes, KeyFile;
  std::string Key; // resolved when the stage runs

private:
  vtkMeshMarkKeyedAlgorithm(const vtkMeshMarkKeyedAlgorithm&) = delete;
  void operator=(const vtkMeshMarkKeyedAlgorithm&) = delete;
};
