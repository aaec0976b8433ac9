// SPDX-License-Identifier: GPL-3.0-or-later
#include "method_domains.h"

#include "vtkMeshMarkMethodFilter.h"

namespace meshmark
{
bool CheckMethodDomains(vtkMeshMarkMethodFilter* filter,
  ParamUse use,
  const std::vector<PropertyValue>& values)
{
  const MethodDescription* m = FindMethod(filter->GetMethodName());
  if (!m)
  {
    vtkErrorWithObjectMacro(filter, << "no method is named " << filter->GetMethodName());
    return false;
  }
  // A property the method does not describe is one it does not use (the
  // robust variant's source search on the other geodesic methods).
  const std::vector<ParamDescription> params = m->StageParams(use);
  std::vector<PropertyValue> used;
  for (const PropertyValue& v : values)
    for (const ParamDescription& p : params)
      if (p.property == v.property)
      {
        used.push_back(v);
        break;
      }
  return CheckDomains(filter, params, used);
}
} // namespace meshmark
