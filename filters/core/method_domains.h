// SPDX-License-Identifier: GPL-3.0-or-later
// A method stage's properties against its method's description (not
// installed: it speaks the descriptions' types): the common ones (bits,
// false alarm) checked by the embed and extract bases, each method's own by
// its class (CheckProperties), before anything runs.
#pragma once

#include "MeshMarkCoreModule.h"
#include "description/method_description.h"
#include "domain_check.h"

#include <vector>

class vtkMeshMarkMethodFilter;

namespace meshmark
{
/// False (after an error on the filter) when a value lies outside the
/// domain of the method's parameter holding it, among the embedding's
/// (use Embed) or the extraction's (use Extract) parameters. A value whose
/// property the method does not describe is not checked (the method does
/// not use it).
MESHMARKCORE_EXPORT bool CheckMethodDomains(vtkMeshMarkMethodFilter* filter,
  ParamUse use,
  const std::vector<PropertyValue>& values);
} // namespace meshmark
