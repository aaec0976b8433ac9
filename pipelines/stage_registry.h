// SPDX-License-Identifier: GPL-3.0-or-later
// The stage registry behind pipeline.h (not installed): each stage's
// description with the factory of its VTK class and, per parameter, the
// property's setter and getter.
#pragma once

#include "pipeline.h"

#include <functional>
#include <map>
#include <string>

class vtkAlgorithm;

namespace meshmark
{
namespace detail
{
/// Sets a checked value (ParamDescription::Check) on the stage's object.
using Setter = std::function<void(vtkAlgorithm*, const ParamDescription&, const std::string&)>;
/// Reads the property back as text (as Check writes it); null for secrets.
using Getter = std::function<std::string(vtkAlgorithm*, const ParamDescription&)>;

struct Binding
{
  Setter set;
  Getter get;
};

struct StageEntry
{
  StageDescription description;
  std::function<vtkSmartPointer<vtkAlgorithm>()> make;
  std::map<std::string, Binding> bindings; // by parameter name
};

/// The entry of a stage type; throws PipelineError naming the known types.
const StageEntry& FindStageEntry(const std::string& type, const std::string& at);
} // namespace detail
} // namespace meshmark
