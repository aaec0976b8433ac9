// SPDX-License-Identifier: GPL-3.0-or-later
// What each watermarking method is, described once: its name, whether it is
// blind or needs the owner's record, its strength (default, largest,
// calibration ceiling: the kernels' constants) and its parameters. The
// filters resolve their defaults and check their values here; the command
// (options, --help, `meshmark methods`), the pipelines, the bench and the
// ParaView plugin read the same descriptions.
//
// Adding a method: a folder filters/<method>/ with its kernel (and its
// description, <method>_description.h: method_list::<method>()), its VTK
// classes and vtk.module, its stage bindings (<method>_stages.cpp), and
// the folder in MESHMARK_METHODS (cmake/MeshMarkKernels.cmake). A private
// method (blind = false) names the owner's record "record" in both stages,
// as the bench and the command expect. The list itself (Methods() and the
// lookups below) is the target meshmark_methods, which links every
// method's kernel.
#pragma once

#include "description/param_description.h"

#include <string>
#include <vector>

namespace meshmark
{
/// Where a method parameter applies.
enum class ParamUse
{
  Embed,   // the embedding only
  Extract, // the extraction only
  Both     // both; the extraction must be given the embedding's value
};

struct MethodParam
{
  ParamDescription param;
  ParamUse use = ParamUse::Both;
  /// A file the embedding writes and the extraction reads (the record).
  bool written_by_embed = false;
};

struct MethodDescription
{
  std::string name;      // "cho-mean": the command's, the stages' and the bench's name
  std::string title;     // "Cho et al. 2007, method I (vertex-norm bin means)"
  std::string reference; // the paper
  bool blind = true;     // false: extraction needs the owner's record
  /// The strength: its meaning, default, largest accepted value (a
  /// strength lies in (0, max_strength]) and the top of the calibration
  /// search (embed --target-mrms, the bench).
  std::string strength_meaning;
  double default_strength = 0;
  double max_strength = 0;
  double calibration_ceiling = 0;
  /// The filters, as the ParaView plugin and `meshmark methods` name them,
  /// and the variant each is set to (the filter's Variant property).
  std::string embed_class, extract_class;
  int variant = 0;
  /// The method's own parameters (beyond the common ones).
  std::vector<MethodParam> params;

  std::string EmbedStage() const { return name + "-embed"; }
  std::string ExtractStage() const { return name + "-extract"; }
  /// The strength as a parameter (Number in (0, max_strength], default).
  ParamDescription StrengthParam(ParamUse use) const;
  /// Every parameter of the embedding (use Embed) or extraction stage
  /// (Extract): the common ones (key, payload, bits, ecc, strength, ...)
  /// and the method's own.
  std::vector<ParamDescription> StageParams(ParamUse use) const;
  /// The method's parameter named so, or nullptr.
  const MethodParam* FindParam(const std::string& name) const;
  /// The strength a filter uses: `strength` when set (> 0), else the
  /// default. Throws std::invalid_argument for a value out of the domain
  /// (negative, NaN, above max_strength).
  double ResolveStrength(double strength) const;
};

/// A choice whose property takes the text (SetOptimiser(const char*)).
ParamDescription TextChoice(ParamDescription p);
/// The owner's record of a private method: written by the embedding, read
/// by the extraction.
MethodParam RecordParam();

/// Every method, in the order the command lists them (meshmark_methods).
const std::vector<MethodDescription>& Methods();
/// The method named so, or nullptr.
const MethodDescription* FindMethod(const std::string& name);
/// The method named so; throws std::invalid_argument naming the known ones.
const MethodDescription& GetMethod(const std::string& name);
/// "cho-mean, cho-var, ...".
std::string MethodNames();

/// The parameters every embedding stage has (key, payload, bits, ecc,
/// diagnostics) and every extraction stage has (key, bits, ecc), strength
/// aside; use Embed or Extract.
std::vector<ParamDescription> CommonStageParams(ParamUse use);

/// The smallest strength calibration tries.
constexpr double kMinCalibrationStrength = 1e-5;
} // namespace meshmark
