// SPDX-License-Identifier: GPL-3.0-or-later
// What every MeshMark parser reads its file with: one cursor over the
// file's bytes (lines, words, text numbers and counts, binary scalars of
// either byte order), one number scanner, and the checks all of them make
// on what they read. Every problem throws InputError naming the file, the
// format and the byte where it was found.
#pragma once

#include "mesh/mesh_types.h"

#include <cctype>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace meshmark::parse
{
/// The binary scalar types of PLY and legacy VTK files.
enum class Scalar
{
  None,
  I8,
  U8,
  I16,
  U16,
  I32,
  U32,
  I64,
  U64,
  F32,
  F64
};

/// Bytes one value takes (0 for None).
inline int SizeOf(Scalar t)
{
  switch (t)
  {
    case Scalar::I8:
    case Scalar::U8:
      return 1;
    case Scalar::I16:
    case Scalar::U16:
      return 2;
    case Scalar::I32:
    case Scalar::U32:
    case Scalar::F32:
      return 4;
    case Scalar::I64:
    case Scalar::U64:
    case Scalar::F64:
      return 8;
    default:
      return 0;
  }
}
bool IsFloat(Scalar t);

/// Reads one binary value as a double (exact for every integer type up to
/// 2^53, which the callers check against their own bounds).
inline double Decode(const unsigned char* p, Scalar t, bool little)
{
  unsigned char b[8];
  const int n = SizeOf(t);
  for (int i = 0; i < n; ++i)
    b[i] = little ? p[i] : p[n - 1 - i];
  switch (t)
  {
    case Scalar::I8:
      return static_cast<std::int8_t>(b[0]);
    case Scalar::U8:
      return b[0];
    case Scalar::I16:
    {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Scalar::U16:
    {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Scalar::I32:
    {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Scalar::U32:
    {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Scalar::I64:
    {
      std::int64_t v;
      std::memcpy(&v, b, 8);
      return static_cast<double>(v);
    }
    case Scalar::U64:
    {
      std::uint64_t v;
      std::memcpy(&v, b, 8);
      return static_cast<double>(v);
    }
    case Scalar::F32:
    {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Scalar::F64:
    {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
    default:
      return 0;
  }
}

/// a * b <= limit, without overflow.
inline bool ProductWithin(std::uint64_t a, std::uint64_t b, std::uint64_t limit)
{
  return b == 0 || a <= limit / b;
}

/// Scans a decimal number at the start of [b, e) as C's strtod would (an
/// optional sign, '+' included; "inf" and "nan" are numbers, which the
/// callers check). ec is not errc() when there is no number.
std::from_chars_result ScanNumber(const char* b, const char* e, double& v);

/// A word of the file for an error message: at most 40 characters, the
/// unprintable ones as '?', in quotes.
std::string Quote(std::string_view s);

/// A cursor over a file's bytes. `comment`, when not 0, starts a comment
/// that runs to the end of the line and that Word() skips (OFF's '#').
class ByteCursor
{
public:
  ByteCursor(const std::string& bytes,
    const std::string& name,
    const char* format,
    char comment = 0)
    : Data(reinterpret_cast<const unsigned char*>(bytes.data()))
    , Size(bytes.size())
    , Name(name)
    , Format(format)
    , Comment(comment)
  {
  }

  [[noreturn]] void Fail(const std::string& what) const;
  std::size_t Left() const { return Size - Pos; }
  bool AtEnd() const { return Pos >= Size; }
  std::size_t Position() const { return Pos; }

  /// The rest of the current line (without "\r\n"), moving past it.
  std::string_view Line();
  /// Next whitespace-separated word (comments skipped); empty at the end.
  std::string_view Word();
  void SkipSpace();
  /// Moves past the end of the current line (binary data follows it).
  void EndOfLine();

  /// A text number; `what` names it in the error.
  double Number(const char* what);
  /// A whole word as a number.
  double ParseNumber(std::string_view w, const char* what) const;
  /// A count or index in [0, max].
  std::uint64_t Count(const char* what, std::uint64_t max);
  std::uint64_t ParseCount(std::string_view w, const char* what, std::uint64_t max) const;

  /// One binary value.
  double Binary(Scalar t, bool little);
  void Skip(std::size_t n);
  const unsigned char* Here() const { return Data + Pos; }
  /// Back to a position read before (a keyword that was only peeked at).
  void Seek(std::size_t p) { Pos = p < Size ? p : Size; }

private:
  bool IsSpace(std::size_t at) const;

  const unsigned char* Data;
  std::size_t Size;
  std::size_t Pos = 0;
  const std::string& Name;
  const char* Format;
  char Comment;
};

// The words and binary values, inline: they are read once per value.
inline bool ByteCursor::IsSpace(std::size_t at) const
{
  return std::isspace(Data[at]) != 0;
}

inline void ByteCursor::SkipSpace()
{
  while (Pos < Size && IsSpace(Pos))
    ++Pos;
}

inline std::string_view ByteCursor::Word()
{
  SkipSpace();
  while (Comment != 0 && Pos < Size && Data[Pos] == static_cast<unsigned char>(Comment))
  {
    EndOfLine();
    SkipSpace();
  }
  const std::size_t start = Pos;
  while (Pos < Size && !IsSpace(Pos) &&
         (Comment == 0 || Data[Pos] != static_cast<unsigned char>(Comment)))
    ++Pos;
  return { reinterpret_cast<const char*>(Data) + start, Pos - start };
}

inline double ByteCursor::Binary(Scalar t, bool little)
{
  const auto n = static_cast<std::size_t>(SizeOf(t));
  if (Left() < n)
    Fail("truncated binary data");
  const double v = Decode(Data + Pos, t, little);
  Pos += n;
  return v;
}

inline void ByteCursor::Skip(std::size_t n)
{
  if (Left() < n)
    Fail("truncated binary data");
  Pos += n;
}

/// An integer index read as a double: integral and within [0, n).
Index CheckedIndex(const ByteCursor& c, double v, std::size_t n, const char* cell, std::size_t at);

/// The three coordinates of a point are finite.
void CheckFinite(const ByteCursor& c, const double* p, std::size_t vertex);
} // namespace meshmark::parse
