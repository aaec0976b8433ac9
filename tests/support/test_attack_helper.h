// SPDX-License-Identifier: GPL-3.0-or-later
// One benchmark attack by its command-line spelling ("simplify:50"), as a
// test helper (needs meshmark_cli and the pipelines).
#pragma once

#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <cstdint>
#include <string>

namespace meshmark_test
{
vtkSmartPointer<vtkPolyData> Attack(vtkPolyData* in,
  const std::string& what,
  std::uint64_t seed = 7);
} // namespace meshmark_test
