// SPDX-License-Identifier: GPL-3.0-or-later
// The evaluation library's error: what went wrong, as the command's exit
// codes name it (docs/usage.md, "Exit codes": 1 failure, 2 usage, 3 input, 4 output).
#pragma once

#include <stdexcept>
#include <string>

namespace meshmark
{
class EvaluationError : public std::runtime_error
{
public:
  enum Kind
  {
    Failure = 1, // a stage failed on valid input
    Usage = 2,   // a bad configuration or option
    Input = 3,   // an unusable input file
    Output = 4   // an output could not be written
  };
  EvaluationError(Kind kind, const std::string& what)
    : std::runtime_error(what)
    , kind(kind)
  {
  }
  Kind kind;
};
} // namespace meshmark
