// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkOutputWindow.h"

#include "vtkLogger.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"

#include <cstdio>
#include <cstdlib>

vtkStandardNewMacro(vtkMeshMarkOutputWindow);

void vtkMeshMarkOutputWindow::DisplayText(const char* text)
{
  static const bool verbose = std::getenv("MESHMARK_VTK_VERBOSE") != nullptr;
  if (verbose && text)
    std::fprintf(stderr, "%s", text);
}

void vtkMeshMarkOutputWindow::Install()
{
  vtkNew<vtkMeshMarkOutputWindow> w;
  vtkOutputWindow::SetInstance(w);
  // VTK also logs errors through its logger straight to stderr.
  if (!std::getenv("MESHMARK_VTK_VERBOSE"))
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
}
