// SPDX-License-Identifier: GPL-3.0-or-later
#include "description/param_description.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace meshmark
{
const char* ParamTypeName(ParamType t)
{
  switch (t)
  {
    case ParamType::Boolean:
      return "boolean";
    case ParamType::Integer:
      return "integer";
    case ParamType::Number:
      return "number";
    case ParamType::String:
      return "string";
    case ParamType::Choice:
      return "choice";
    case ParamType::File:
      return "file";
    case ParamType::Secret:
      return "secret";
  }
  return "string";
}

namespace
{
ParamDescription Described(const char* name,
  ParamType type,
  const char* property,
  std::string default_value,
  const char* help)
{
  ParamDescription p;
  p.name = name;
  p.type = type;
  p.property = property;
  p.default_value = std::move(default_value);
  p.help = help;
  return p;
}
} // namespace

ParamDescription BooleanParam(const char* name, const char* property, const char* help)
{
  return Described(name, ParamType::Boolean, property, "false", help);
}

ParamDescription IntegerParam(const char* name,
  const char* property,
  long long default_value,
  double min,
  double max,
  const char* help)
{
  ParamDescription p =
    Described(name, ParamType::Integer, property, std::to_string(default_value), help);
  p.min = min;
  p.max = max;
  return p;
}

ParamDescription NumberParam(const char* name,
  const char* property,
  double default_value,
  double min,
  double max,
  const char* help)
{
  ParamDescription p =
    Described(name, ParamType::Number, property, NumberText(default_value), help);
  p.min = min;
  p.max = max;
  return p;
}

ParamDescription ChoiceParam(const char* name,
  const char* property,
  std::vector<std::string> choices,
  const char* default_value,
  const char* help)
{
  ParamDescription p = Described(name, ParamType::Choice, property, default_value, help);
  p.choices = std::move(choices);
  return p;
}

ParamDescription FileParam(const char* name, const char* property, bool required, const char* help)
{
  ParamDescription p = Described(name, ParamType::File, property, "", help);
  p.required = required;
  return p;
}

ParamDescription StringParam(const char* name,
  const char* property,
  const char* default_value,
  const char* help)
{
  return Described(name, ParamType::String, property, default_value, help);
}

std::string NumberText(double v)
{
  // The shortest of %.15g .. %.17g that reads back to the same double.
  char buf[40];
  for (int prec = 15; prec <= 17; ++prec)
  {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v)
      break;
  }
  return buf;
}

double ParseNumber(const std::string& text)
{
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(s, &end);
  if (text.empty() || end != s + text.size() || text.find_first_of(" \t\n") != std::string::npos)
    throw std::invalid_argument("'" + text + "' is not a number");
  if (!std::isfinite(d) || errno == ERANGE)
    throw std::invalid_argument("'" + text + "' is not a finite number");
  return d;
}

long long ParseInteger(const std::string& text)
{
  const char* s = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(s, &end, 10);
  if (text.empty() || end != s + text.size() || errno == ERANGE ||
      text.find_first_of(" \t\n") != std::string::npos)
    throw std::invalid_argument("'" + text + "' is not an integer");
  return i;
}

bool ParseBoolean(const std::string& v)
{
  if (v == "true" || v == "1" || v == "yes" || v == "on")
    return true;
  if (v == "false" || v == "0" || v == "no" || v == "off")
    return false;
  throw std::invalid_argument("'" + v + "' is not a boolean (true or false)");
}

std::string ParamDescription::Flag() const
{
  std::string f = "--" + name;
  for (char& c : f)
    if (c == '_')
      c = '-';
  return f;
}

std::string ParamDescription::DomainText() const
{
  auto bound = [](double v) { return NumberText(v); };
  switch (type)
  {
    case ParamType::Boolean:
      return "true or false";
    case ParamType::Choice:
    {
      std::string s = "one of ";
      for (std::size_t i = 0; i < choices.size(); ++i)
        s += (i ? ", " : "") + choices[i];
      return s;
    }
    case ParamType::Integer:
    case ParamType::Number:
    {
      const bool lo = std::isfinite(min), hi = std::isfinite(max);
      if (!lo && !hi)
        return type == ParamType::Integer ? "an integer" : "a finite number";
      if (!hi)
        return std::string(min_open ? "above " : "at least ") + bound(min);
      if (!lo)
        return std::string(max_open ? "below " : "at most ") + bound(max);
      return std::string("in ") + (min_open ? "(" : "[") + bound(min) + ", " + bound(max) +
             (max_open ? ")" : "]");
    }
    default:
      return "";
  }
}

double ParamDescription::CheckNumber(double v) const
{
  const bool ok = std::isfinite(v) && (min_open ? v > min : v >= min) &&
                  (max_open ? v < max : v <= max) &&
                  (type != ParamType::Integer || v == std::floor(v));
  if (!ok)
    throw std::invalid_argument(
      name + ": " + NumberText(v) + " is out of range (" + name + " is " + DomainText() + ")");
  return v;
}

int ParamDescription::ChoiceIndex(const std::string& value) const
{
  for (std::size_t i = 0; i < choices.size(); ++i)
    if (choices[i] == value)
      return static_cast<int>(i);
  throw std::invalid_argument(name + ": '" + value + "' is not " + DomainText());
}

std::string ParamDescription::Check(const std::string& value) const
{
  try
  {
    switch (type)
    {
      case ParamType::Boolean:
        return ParseBoolean(value) ? "true" : "false";
      case ParamType::Integer:
      {
        const long long i = ParseInteger(value);
        CheckNumber(static_cast<double>(i));
        return std::to_string(i);
      }
      case ParamType::Number:
        return NumberText(CheckNumber(ParseNumber(value)));
      case ParamType::Choice:
        ChoiceIndex(value);
        return value;
      case ParamType::File:
        if (value.empty() || value.find('\0') != std::string::npos)
          throw std::invalid_argument("a file name must not be empty");
        return value;
      default:
        return value;
    }
  }
  catch (const std::invalid_argument& e)
  {
    const std::string what = e.what();
    // Messages from CheckNumber and ChoiceIndex already name the parameter.
    if (what.compare(0, name.size() + 1, name + ":") == 0)
      throw;
    throw std::invalid_argument(
      name + ": " + what + (DomainText().empty() ? "" : " (" + name + " is " + DomainText() + ")"));
  }
}

ParamDescription SeedParam(const char* help)
{
  return IntegerParam("seed", "Seed", 0, 0, kMaxSeed, help);
}

std::string DomainViolation(const std::vector<ParamDescription>& params,
  const std::vector<PropertyValue>& values)
{
  for (const PropertyValue& v : values)
  {
    const ParamDescription* d = nullptr;
    for (const ParamDescription& p : params)
      if (p.property == v.property)
        d = &p;
    if (!d)
      throw std::logic_error(std::string("no parameter describes the property ") + v.property);
    const std::string domain = " (" + d->name + " is " + d->DomainText() + ")";
    switch (d->type)
    {
      case ParamType::Choice:
        if (d->choice_as_text)
        {
          const std::string text = v.text ? v.text : "";
          try
          {
            d->ChoiceIndex(text);
          }
          catch (const std::invalid_argument&)
          {
            return std::string(v.property) + " = '" + text + "' is not a choice" + domain;
          }
          break;
        }
        if (!(v.number >= 0 && v.number < static_cast<double>(d->choices.size()) &&
              v.number == std::floor(v.number)))
          return std::string(v.property) + " = " + NumberText(v.number) +
                 " is not the index of a choice (0 to " + std::to_string(d->choices.size() - 1) +
                 ": " + d->DomainText() + ")";
        break;
      case ParamType::Integer:
      case ParamType::Number:
        try
        {
          d->CheckNumber(v.number);
        }
        catch (const std::invalid_argument&)
        {
          return std::string(v.property) + " = " + NumberText(v.number) + " is out of range" +
                 domain;
        }
        break;
      default:
        throw std::logic_error(std::string("the property ") + v.property + " has no domain");
    }
  }
  return "";
}
} // namespace meshmark
