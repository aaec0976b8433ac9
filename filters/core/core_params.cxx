// SPDX-License-Identifier: GPL-3.0-or-later
#include "core_params.h"

namespace meshmark::core_params
{
std::vector<ParamDescription> Sanitize()
{
  std::vector<ParamDescription> p = { BooleanParam(
                                        "merge_points", "MergePoints", "merge coincident vertices"),
    NumberParam("merge_tolerance",
      "MergeTolerance",
      0,
      0,
      0.1,
      "merge distance as a fraction of the bounding-box diagonal"),
    BooleanParam("drop_duplicates", "DropDuplicateFaces", "drop duplicate faces") };
  p[2].default_value = "true";
  return p;
}

std::vector<ParamDescription> Restore()
{
  return { BooleanParam("merge_points", "MergePoints", "as the sanitize stage that came before"),
    NumberParam(
      "merge_tolerance", "MergeTolerance", 0, 0, 0.1, "as the sanitize stage that came before") };
}
} // namespace meshmark::core_params
