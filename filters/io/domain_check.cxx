// SPDX-License-Identifier: GPL-3.0-or-later
#include "domain_check.h"

#include "vtkObject.h"

#include <stdexcept>

namespace meshmark
{
bool CheckDomains(vtkObject* filter,
  const std::vector<ParamDescription>& params,
  const std::vector<PropertyValue>& values,
  const std::string& context)
{
  std::string why;
  try
  {
    why = DomainViolation(params, values);
  }
  catch (const std::logic_error& e)
  {
    why = e.what();
  }
  if (why.empty())
    return true;
  vtkErrorWithObjectMacro(
    filter, << filter->GetClassName() << ": " << why << (context.empty() ? "" : ", ") << context);
  return false;
}
} // namespace meshmark
