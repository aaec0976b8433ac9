// SPDX-License-Identifier: GPL-3.0-or-later
// Pipelines from JSON: stages by type, their parameters and connections,
// turned into connected VTK filters.
//
//   { "name": "embed",
//     "stages": [
//       { "id": "reader", "type": "read", "params": { "file": "${input}" } },
//       { "id": "clean", "type": "sanitize" },            // input: previous stage
//       { "id": "mark", "type": "cho-mean-embed", "input": "clean",
//         "params": { "key": "${key}", "strength": "${strength:-0.02}" } },
//       { "id": "inspect", "type": "write", "input": "mark:1", "when": "inspect",
//         "params": { "file": "${inspect}" } } ] }
//
// String values may use ${var} and ${var:-default}. A parameter whose whole
// value is ${var} with var unset (and no default) is left at the stage's
// default; a stage with "when": "var" exists only when var is set.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vtkSmartPointer.h"

class vtkAlgorithm;

namespace meshmark
{
using Variables = std::map<std::string, std::string>;

/// A malformed description: unknown stage type or parameter, bad value, bad
/// connection. The message names the stage and the parameter.
class PipelineError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A failure while running, with the kind of thing that failed.
class RunError : public std::runtime_error
{
public:
  enum Kind
  {
    Input,     // the input file or mesh is unusable
    Output,    // an output could not be written
    Processing // a stage failed on otherwise valid input
  };
  RunError(Kind kind, const std::string& what)
    : std::runtime_error(what)
    , kind(kind)
  {
  }
  Kind kind;
};

struct ParamInfo
{
  std::string name;
  std::string type; // "string", "number", "integer", "boolean", "secret"
  std::string help;
};

struct StageInfo
{
  std::string type;
  std::string help;
  bool source = false; // no input
  std::vector<ParamInfo> params;
};

/// Every stage type a pipeline may use.
std::vector<StageInfo> ListStageTypes();

/// One stage, unconnected, with its parameters set (values as in a
/// pipeline's "params"). Throws PipelineError for an unknown type/parameter.
vtkSmartPointer<vtkAlgorithm> MakeStage(const std::string& type,
  const std::map<std::string, std::string>& params);

class Pipeline
{
public:
  /// Throws PipelineError.
  Pipeline(const nlohmann::json& description, const Variables& vars);
  ~Pipeline();
  Pipeline(Pipeline&&) noexcept;

  /// Runs every sink (stages nothing else reads from). Throws RunError.
  /// progress: print progress to stderr.
  void Run(bool progress);

  const std::string& Name() const;
  /// nullptr if the stage does not exist (or its "when" was unset).
  vtkAlgorithm* Stage(const std::string& id) const;
  /// Stage ids in description order.
  std::vector<std::string> StageIds() const;
  /// The type of stage id ("" if none).
  std::string StageType(const std::string& id) const;
  /// Warnings the stages emitted while running.
  const std::vector<std::string>& Warnings() const;
  /// Forgets the errors and warnings of earlier updates (a calibration's
  /// trial runs), so that the next Run reports only its own.
  void ClearMessages();

private:
  struct Impl;
  std::unique_ptr<Impl> P;
};

/// The pipelines shipped with MeshMark (embed, extract, info, attack ...).
const nlohmann::json& ShippedPipeline(const std::string& name);
std::vector<std::string> ShippedPipelineNames();
} // namespace meshmark
