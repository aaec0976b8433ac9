// SPDX-License-Identifier: GPL-3.0-or-later
// A filter's properties against their descriptions' domains (not
// installed: it speaks the descriptions' types). Every stage calls it
// before it runs, so that a value outside its domain fails the run with an
// error naming the domain (the output left empty), whichever front end set
// it: the command, a pipeline, ParaView or C++.
#pragma once

#include "MeshMarkIOModule.h"
#include "description/param_description.h"

#include <string>
#include <vector>

class vtkObject;

namespace meshmark
{
/// False (after a vtkErrorWithObjectMacro on `filter` naming the property,
/// its value and its domain) when a value lies outside the domain of the
/// parameter that holds it (DomainViolation); `context` ("time step 2 of
/// the level series") is added to the message.
MESHMARKIO_EXPORT bool CheckDomains(vtkObject* filter,
  const std::vector<ParamDescription>& params,
  const std::vector<PropertyValue>& values,
  const std::string& context = "");
} // namespace meshmark
