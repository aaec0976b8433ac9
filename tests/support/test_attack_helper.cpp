// SPDX-License-Identifier: GPL-3.0-or-later
#include "test_attack_helper.h"

#include "attack_protocol.h"
#include "pipeline.h"

#include "vtkAlgorithm.h"

#include <gtest/gtest.h>

namespace meshmark_test
{
vtkSmartPointer<vtkPolyData> Attack(vtkPolyData* in, const std::string& what, std::uint64_t seed)
{
  const auto colon = what.find(':');
  const meshmark::AttackSpec* spec = meshmark::FindAttack(what.substr(0, colon));
  EXPECT_NE(spec, nullptr) << what;
  if (!spec)
    return nullptr;
  auto a = meshmark::MakeStage(spec->stage,
    meshmark::AttackParams(*spec, colon == std::string::npos ? "" : what.substr(colon + 1), seed));
  a->SetInputDataObject(in);
  a->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(vtkPolyData::SafeDownCast(a->GetOutputDataObject(0)));
  return out;
}
} // namespace meshmark_test
