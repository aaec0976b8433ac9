// SPDX-License-Identifier: GPL-3.0-or-later
/**
 * @class vtkMeshMarkOutputWindow
 * @brief An output window that keeps VTK's own diagnostics (with source
 * file, line and object address) off the terminal: MeshMark reports errors
 * itself through vtkMeshMarkErrorObserver. Set MESHMARK_VTK_VERBOSE=1 to
 * see VTK's messages on stderr.
 */
#pragma once

#include "MeshMarkIOModule.h"
#include "vtkOutputWindow.h"

class MESHMARKIO_EXPORT vtkMeshMarkOutputWindow : public vtkOutputWindow
{
public:
  static vtkMeshMarkOutputWindow* New();
  vtkTypeMacro(vtkMeshMarkOutputWindow, vtkOutputWindow);
  void DisplayText(const char* text) override;

  /// Makes an instance VTK's global output window.
  static void Install();

protected:
  vtkMeshMarkOutputWindow() = default;
  ~vtkMeshMarkOutputWindow() override = default;

private:
  vtkMeshMarkOutputWindow(const vtkMeshMarkOutputWindow&) = delete;
  void operator=(const vtkMeshMarkOutputWindow&) = delete;
};
