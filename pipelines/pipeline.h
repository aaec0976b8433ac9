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
// ${key} (the key, from meshmark run --key-file) expands only in a key
// parameter: never in a file name, a type, an input or "options" text.
// "options": a JSON object of further parameters, or "${var}" naming a
// variable that holds one as JSON text (the shipped pipelines pass a
// method's options so: one object, not one variable per option).
// "input": a stage id, "id:port", or a list of them for a stage with
// several inputs (compare: [reference, distorted]).
#pragma once

#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "description/param_description.h"
#include "vtkSmartPointer.h"

class vtkAlgorithm;

namespace meshmark
{
using Variables = std::map<std::string, std::string>;

/// A pipeline holds at most this many stages (the shipped ones hold 9): a
/// description of 10^4 stages took minutes and a gigabyte to refuse.
constexpr std::size_t kMaxStages = 256;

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

struct PortDescription
{
  std::string name; // "Input", "Reference", "Diagnostics", ...
  std::string help;
  bool optional = false;
  /// An input that also takes a multiblock of surfaces (ParaView's glTF
  /// and multi-piece readers), appended and marked as one.
  bool blocks = true;
};

/// An attack of the benchmark's protocol, by its command-line name, made by
/// the stage that describes it (`meshmark attack`, the bench and the
/// ParaView time series read these: evaluation/attack_protocol.h).
struct AttackSpec
{
  const char* name;
  const char* levelParam; // nullptr: takes no level
  const char* unit;
  const char* levels; // the protocol's levels, space-separated ("-": none)
  const char* extra;  // a fixed parameter "k=v", or nullptr
  std::string stage;  // the stage's type (set by the registry)
  /// A deployment attack (what publishing a copy does: compression, level
  /// of detail), not one of the published benchmark protocol's.
  bool deployment = false;
};

/// One pipeline stage, described once: what `meshmark run` builds, what
/// `meshmark stages` prints and what the ParaView plugin's XML is made of.
struct StageDescription
{
  std::string type;      // as pipelines name it: "geodesic-var-embed"
  std::string vtk_class; // "vtkGeodesicEmbed"
  std::string label;     // "MeshMark geodesic-var embed"
  std::string help;
  std::vector<PortDescription> inputs, outputs; // no inputs: a source
  std::vector<ParamDescription> params;
  /// Properties the stage sets itself (the method's Variant), property -> value.
  std::vector<std::pair<std::string, std::string>> fixed;
  /// The method of an embed or extract stage ("" otherwise).
  std::string method;
  /// What its failures are about (its input, an output, or processing).
  RunError::Kind failure = RunError::Processing;
  /// The protocol attacks this stage makes (a stage of two inputs: the
  /// collusion attacks), in the protocol's order.
  std::vector<AttackSpec> attacks;

  const ParamDescription* FindParam(const std::string& name) const;
};

/// Every stage type a pipeline may use, in a stable order.
const std::vector<StageDescription>& StageDescriptions();
/// The stage type named so; throws PipelineError naming the known ones.
const StageDescription& GetStageDescription(const std::string& type);
/// A stage object's parameter read back as text (as ParamDescription::Check
/// writes it). Throws PipelineError for an unknown or secret parameter.
std::string StageParameterValue(vtkAlgorithm* stage,
  const std::string& type,
  const std::string& name);

/// One stage, unconnected, with its parameters set (values as in a
/// pipeline's "params", checked against the stage's description). Throws
/// PipelineError for an unknown type, parameter or a value out of domain.
vtkSmartPointer<vtkAlgorithm> MakeStage(const std::string& type,
  const std::map<std::string, std::string>& params);

/// The names of the variables a pipeline description refers to (${name}
/// and ${name:-default} in any string of it), for refusing a variable set
/// that it never uses.
std::set<std::string> VariablesUsed(const nlohmann::json& description);

class Pipeline
{
public:
  /// Throws PipelineError; RunError (Input) for an unreadable key file.
  Pipeline(const nlohmann::json& description, const Variables& vars);
  ~Pipeline();
  Pipeline(Pipeline&&) noexcept;

  /// Changes a parameter of a built stage (value as in "params", checked
  /// against the stage's description), for rerunning the pipeline with
  /// only that changed (the batch's next licensee: payload and output).
  /// A file parameter is checked against the pipeline's other files as the
  /// constructor does. Throws PipelineError.
  void SetParameter(const std::string& id, const std::string& name, const std::string& value);

  /// Runs every sink (stages nothing else reads from). Throws RunError.
  /// progress: print progress to stderr.
  void Run(bool progress);
  /// Updates one stage (and what it reads), then throws RunError as Run
  /// does for the first error of any stage or a non-finite point in its
  /// output. Throws PipelineError for an unknown stage.
  void UpdateChecked(const std::string& id);

  /// Wall seconds of each stage's own work in the last Run (description
  /// order; a stage not updated: 0).
  std::vector<std::pair<std::string, double>> StageSeconds() const;

  const std::string& Name() const;
  /// nullptr if the stage does not exist (or its "when" was unset).
  vtkAlgorithm* Stage(const std::string& id) const;
  /// Stage ids in description order.
  std::vector<std::string> StageIds() const;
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
} // namespace meshmark
