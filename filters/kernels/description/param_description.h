// SPDX-License-Identifier: GPL-3.0-or-later
// One parameter of a method or a pipeline stage, described once: its name
// (as pipelines, the bench and JSON spell it), type, default, domain and one
// line of documentation, and the VTK property that holds it. The command's
// options and --help, the pipeline registry, the bench and the ParaView
// plugin all read these, and every value any of them takes is checked here.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace meshmark
{
enum class ParamType
{
  Boolean, // "true"/"false" (also 1/0, yes/no, on/off)
  Integer, // within [min, max]
  Number,  // finite, within min..max (each end open or closed)
  String,  // free text (a payload in hex, ...)
  Choice,  // one of `choices`; the VTK property takes its index
  File,    // a file name (read or written by the stage)
  Secret   // the key: bytes, never saved in a state file or printed
};

/// "boolean", "integer", "number", "string", "choice", "file", "secret".
const char* ParamTypeName(ParamType t);

struct ParamDescription
{
  std::string name; // "area_weighted"; on the command line "--area-weighted"
  ParamType type = ParamType::String;
  /// The default as text ("" when there is none: unset or required).
  std::string default_value;
  /// Integer and Number: bounds (inclusive unless *_open).
  double min = -HUGE_VAL, max = HUGE_VAL;
  bool min_open = false, max_open = false;
  std::vector<std::string> choices; // Choice
  std::string help;                 // one line
  /// The VTK property that holds it: Set<property>() on the stage's class.
  std::string property;
  /// The stage cannot run without it (e.g. the owner's record).
  bool required = false;
  /// Choice: the property takes the value's text, not its index.
  bool choice_as_text = false;
  /// File: the stage writes it (an output), rather than reading it.
  bool written = false;

  /// The command-line spelling: "--area-weighted".
  std::string Flag() const;
  /// The domain in words: "in (0, 0.49]", "one of spread, icosahedron, key",
  /// "true or false", "" for free text.
  std::string DomainText() const;
  /// Checks a value given as text (a pipeline parameter, an option) and
  /// returns it in canonical form (booleans "true"/"false", numbers at full
  /// precision). Throws std::invalid_argument naming the parameter, the
  /// value and the domain.
  std::string Check(const std::string& value) const;
  /// Checks a number against the domain; throws std::invalid_argument.
  double CheckNumber(double v) const;
  /// The index of a Choice value; throws std::invalid_argument.
  int ChoiceIndex(const std::string& value) const;
};

/// Descriptions of each type (property: the VTK property, "" if none).
ParamDescription BooleanParam(const char* name, const char* property, const char* help);
/// An integer in [min, max] (a default inside it).
ParamDescription IntegerParam(const char* name,
  const char* property,
  long long default_value,
  double min,
  double max,
  const char* help);
/// A finite real number in [min, max] (a default inside it).
ParamDescription NumberParam(const char* name,
  const char* property,
  double default_value,
  double min,
  double max,
  const char* help);
/// One of `choices` (non-empty; the default one of them).
ParamDescription ChoiceParam(const char* name,
  const char* property,
  std::vector<std::string> choices,
  const char* default_value,
  const char* help);
/// A file path (required: the method cannot run without it).
ParamDescription FileParam(const char* name, const char* property, bool required, const char* help);
/// Free text.
ParamDescription StringParam(const char* name,
  const char* property,
  const char* default_value,
  const char* help);

/// Parses text as the parameter types read it; throw std::invalid_argument.
/// ParseNumber: a finite decimal number, the whole text (no NaN or Inf).
double ParseNumber(const std::string& text);
/// ParseInteger: a decimal integer that fits in long long, the whole text.
long long ParseInteger(const std::string& text);
/// ParseBoolean: "true", "false", "1" or "0".
bool ParseBoolean(const std::string& text);
/// A double as text that reads back to the same double ("%.17g", shortest).
std::string NumberText(double v);

/// The largest seed a parameter takes (a vtkIdType, long long).
constexpr double kMaxSeed = 9223372036854775807.0;
/// A seed of an attack's or a metric's randomness.
ParamDescription SeedParam(const char* help = "seed of the attack's randomness");

/// A property's value as a filter holds it: a number (an Integer's, a
/// Number's, a Choice's index) or, for a choice that takes its text
/// (choice_as_text), the text.
struct PropertyValue
{
  const char* property;
  double number = 0;
  const char* text = nullptr;
};
/// Checks a filter's values against the domains of the parameters that
/// hold them (ParamDescription::property): "" when each value lies in its
/// domain, else why the first does not, naming the property, the value and
/// the domain. A value whose property no parameter names is a logic_error
/// (a filter and its description out of step).
std::string DomainViolation(const std::vector<ParamDescription>& params,
  const std::vector<PropertyValue>& values);
} // namespace meshmark
