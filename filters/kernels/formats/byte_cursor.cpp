// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/byte_cursor.h"

#include "mesh/mesh_types.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace meshmark::parse
{
std::string Quote(std::string_view s)
{
  std::string out(s.substr(0, 40));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
      c = '?';
  return "'" + out + (s.size() > 40 ? "...'" : "'");
}

bool IsFloat(Scalar t)
{
  return t == Scalar::F32 || t == Scalar::F64;
}

std::from_chars_result ScanNumber(const char* b, const char* e, double& v)
{
  // from_chars takes a '-' but not a '+'; strtod takes both (once).
  if (b < e && *b == '+' && (e - b == 1 || b[1] != '-'))
    ++b;
  return std::from_chars(b, e, v);
}

void ByteCursor::Fail(const std::string& what) const
{
  throw InputError(Name + ": " + what + " (" + Format + " file, byte " + std::to_string(Pos) + ")");
}

std::string_view ByteCursor::Line()
{
  const std::size_t start = Pos;
  while (Pos < Size && Data[Pos] != '\n')
    ++Pos;
  std::size_t end = Pos;
  if (Pos < Size)
    ++Pos;
  if (end > start && Data[end - 1] == '\r')
    --end;
  return { reinterpret_cast<const char*>(Data) + start, end - start };
}

void ByteCursor::EndOfLine()
{
  while (Pos < Size && Data[Pos] != '\n')
    ++Pos;
  if (Pos < Size)
    ++Pos;
}

double ByteCursor::Number(const char* what)
{
  const std::string_view w = Word();
  if (w.empty())
    Fail(std::string("truncated: expected ") + what + " but the file ends");
  return ParseNumber(w, what);
}

double ByteCursor::ParseNumber(std::string_view w, const char* what) const
{
  double v = 0;
  const char* e = w.data() + w.size();
  auto r = ScanNumber(w.data(), e, v);
  if (r.ec == std::errc::result_out_of_range)
    Fail(std::string("out-of-range ") + what + " " + Quote(w));
  if (r.ec != std::errc() || r.ptr != e)
    Fail(std::string("bad ") + what + " " + Quote(w));
  return v;
}

std::uint64_t ByteCursor::Count(const char* what, std::uint64_t max)
{
  const std::string_view w = Word();
  if (w.empty())
    Fail(std::string("truncated: expected ") + what + " but the file ends");
  return ParseCount(w, what, max);
}

std::uint64_t ByteCursor::ParseCount(std::string_view w, const char* what, std::uint64_t max) const
{
  std::uint64_t v = 0;
  auto r = std::from_chars(w.data(), w.data() + w.size(), v);
  if (r.ec != std::errc() || r.ptr != w.data() + w.size())
    Fail(std::string("bad ") + what + " " + Quote(w) + " (not a non-negative integer)");
  if (v > max)
    Fail(
      std::string(what) + " " + std::to_string(v) + " is over the limit of " + std::to_string(max));
  return v;
}

Index CheckedIndex(const ByteCursor& c, double v, std::size_t n, const char* cell, std::size_t at)
{
  if (!(v >= 0) || v != std::floor(v) || v >= static_cast<double>(n))
  {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    c.Fail(std::string(cell) + " " + std::to_string(at) + " uses vertex " + buf +
           ", but there are only " + std::to_string(n) + " vertices");
  }
  return static_cast<Index>(v);
}

void CheckFinite(const ByteCursor& c, const double* p, std::size_t vertex)
{
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    c.Fail("vertex " + std::to_string(vertex) + " has a non-finite coordinate (NaN or Inf)");
}
} // namespace meshmark::parse
