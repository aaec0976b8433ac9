// SPDX-License-Identifier: GPL-3.0-or-later
#include "vtkMeshMarkErrorObserver.h"

#include "vtkObject.h"

vtkMeshMarkErrorObserver* vtkMeshMarkErrorObserver::New()
{
  return new vtkMeshMarkErrorObserver;
}

void vtkMeshMarkErrorObserver::Watch(vtkObject* obj)
{
  obj->AddObserver(vtkCommand::ErrorEvent, this);
  obj->AddObserver(vtkCommand::WarningEvent, this);
}

void vtkMeshMarkErrorObserver::Execute(vtkObject*, unsigned long eventId, void* callData)
{
  const std::string msg = CleanMessage(static_cast<const char*>(callData));
  if (eventId == vtkCommand::ErrorEvent)
    this->Errors.push_back(msg);
  else
    this->Warnings.push_back(msg);
}

void vtkMeshMarkErrorObserver::Clear()
{
  this->Errors.clear();
  this->Warnings.clear();
}

std::string vtkMeshMarkErrorObserver::CleanMessage(const char* text)
{
  std::string s = text ? text : "";
  // "ERROR: In /path/file.cxx, line 12\nvtkClass (0x1234): message\n\n"
  if (s.rfind("ERROR: In ", 0) == 0 || s.rfind("Warning: In ", 0) == 0)
  {
    const auto nl = s.find('\n');
    if (nl != std::string::npos)
      s = s.substr(nl + 1);
  }
  const auto tag = s.find("): ");
  if (tag != std::string::npos && s.rfind("vtk", 0) == 0)
    s = s.substr(tag + 3);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
    s.pop_back();
  return s;
}
