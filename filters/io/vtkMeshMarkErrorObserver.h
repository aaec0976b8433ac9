// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkErrorObserver
 * @brief Collects the ErrorEvent and WarningEvent messages of the algorithms
 * it observes, so that a program can report them itself (clean text, no
 * source file and line) instead of VTK printing them.
 */
#pragma once

#include "MeshMarkIOModule.h"
#include "vtkCommand.h"

#include <string>
#include <vector>

class MESHMARKIO_EXPORT vtkMeshMarkErrorObserver : public vtkCommand
{
public:
  static vtkMeshMarkErrorObserver* New();
  vtkBaseTypeMacro(vtkMeshMarkErrorObserver, vtkCommand);

  /// Observe errors and warnings of obj.
  void Watch(vtkObject* obj);
  void Execute(vtkObject* caller, unsigned long eventId, void* callData) override;

  bool HasError() const { return !this->Errors.empty(); }
  const std::vector<std::string>& GetErrors() const { return this->Errors; }
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }
  void Clear();

  /// The message text of a VTK error string (drops "ERROR: In file, line N"
  /// and the "vtkClass (0x...): " prefix).
  static std::string CleanMessage(const char* vtkMessage);

protected:
  vtkMeshMarkErrorObserver() = default;
  ~vtkMeshMarkErrorObserver() override = default;

private:
  std::vector<std::string> Errors;
  std::vector<std::string> Warnings;
};
