// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/mesh_readers.h"

#include "formats/text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <string_view>
#include <unordered_map>

namespace meshmark
{
namespace
{
std::string Quote(std::string_view s)
{
  std::string out(s.substr(0, 40));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
      c = '?';
  return "'" + out + (s.size() > 40 ? "...'" : "'");
}

std::string Num(double v)
{
  return NumberWithDigits(v, 15);
}

// --- Scalar types shared by PLY and legacy VTK -------------------------------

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

int SizeOf(Scalar t)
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

bool IsFloat(Scalar t)
{
  return t == Scalar::F32 || t == Scalar::F64;
}

// Reads one binary value as a double (exact for every integer type up to
// 2^53, which the callers check against their own bounds).
double Decode(const unsigned char* p, Scalar t, bool little)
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

// a * b <= limit, without overflow.
bool ProductWithin(std::uint64_t a, std::uint64_t b, std::uint64_t limit)
{
  return b == 0 || a <= limit / b;
}

// --- A cursor over the file's bytes -----------------------------------------

class Cursor
{
public:
  Cursor(const std::string& bytes, const std::string& name, const char* format)
    : Data(reinterpret_cast<const unsigned char*>(bytes.data()))
    , Size(bytes.size())
    , Name(name)
    , Format(format)
  {
  }

  [[noreturn]] void Fail(const std::string& what) const
  {
    throw InputError(
      Name + ": " + what + " (" + Format + " file, byte " + std::to_string(Pos) + ")");
  }
  std::size_t Left() const { return Size - Pos; }
  bool AtEnd() const { return Pos >= Size; }
  std::size_t Position() const { return Pos; }

  // The rest of the current line (without "\r\n"), moving past it.
  std::string_view Line()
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

  // Next whitespace-separated word; empty at the end of the data.
  std::string_view Word()
  {
    SkipSpace();
    const std::size_t start = Pos;
    while (Pos < Size && !std::isspace(Data[Pos]))
      ++Pos;
    return { reinterpret_cast<const char*>(Data) + start, Pos - start };
  }

  void SkipSpace()
  {
    while (Pos < Size && std::isspace(Data[Pos]))
      ++Pos;
  }

  // Moves past the end of the current line (binary data follows it).
  void EndOfLine()
  {
    while (Pos < Size && Data[Pos] != '\n')
      ++Pos;
    if (Pos < Size)
      ++Pos;
  }

  // A text number; `what` names it in the error.
  double Number(const char* what)
  {
    const std::string_view w = Word();
    if (w.empty())
      Fail(std::string("truncated: expected ") + what + " but the file ends");
    return ParseNumber(w, what);
  }
  double ParseNumber(std::string_view w, const char* what) const
  {
    double v = 0;
    const char* b = w.data();
    const char* e = b + w.size();
    if (b < e && *b == '+')
      ++b;
    auto r = std::from_chars(b, e, v);
    if (r.ec == std::errc::result_out_of_range)
      Fail(std::string("out-of-range ") + what + " " + Quote(w));
    if (r.ec != std::errc() || r.ptr != e)
      Fail(std::string("bad ") + what + " " + Quote(w));
    return v;
  }

  // A count or index in [0, max].
  std::uint64_t Count(const char* what, std::uint64_t max)
  {
    const std::string_view w = Word();
    if (w.empty())
      Fail(std::string("truncated: expected ") + what + " but the file ends");
    return ParseCount(w, what, max);
  }
  std::uint64_t ParseCount(std::string_view w, const char* what, std::uint64_t max) const
  {
    std::uint64_t v = 0;
    auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size())
      Fail(std::string("bad ") + what + " " + Quote(w) + " (not a non-negative integer)");
    if (v > max)
      Fail(std::string(what) + " " + std::to_string(v) + " is over the limit of " +
           std::to_string(max));
    return v;
  }

  double Binary(Scalar t, bool little)
  {
    const auto n = static_cast<std::size_t>(SizeOf(t));
    if (Left() < n)
      Fail("truncated binary data");
    const double v = Decode(Data + Pos, t, little);
    Pos += n;
    return v;
  }
  void Skip(std::size_t n)
  {
    if (Left() < n)
      Fail("truncated binary data");
    Pos += n;
  }
  const unsigned char* Here() const { return Data + Pos; }
  // Back to a position read before (a keyword that was only peeked at).
  void Seek(std::size_t p) { Pos = std::min(p, Size); }

private:
  const unsigned char* Data;
  std::size_t Size;
  std::size_t Pos = 0;
  const std::string& Name;
  const char* Format;
};

// An integer index read as a double: integral and within [0, n).
Index CheckedIndex(const Cursor& c, double v, std::size_t n, const char* cell, std::size_t at)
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

void CheckFinite(const Cursor& c, const double* p, std::size_t vertex)
{
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    c.Fail("vertex " + std::to_string(vertex) + " has a non-finite coordinate (NaN or Inf)");
}

// --- PLY ----------------------------------------------------------------------

Scalar PlyType(std::string_view t)
{
  static const std::pair<const char*, Scalar> types[] = { { "char", Scalar::I8 },
    { "uchar", Scalar::U8 },
    { "short", Scalar::I16 },
    { "ushort", Scalar::U16 },
    { "int", Scalar::I32 },
    { "uint", Scalar::U32 },
    { "float", Scalar::F32 },
    { "double", Scalar::F64 },
    { "int8", Scalar::I8 },
    { "uint8", Scalar::U8 },
    { "int16", Scalar::I16 },
    { "uint16", Scalar::U16 },
    { "int32", Scalar::I32 },
    { "uint32", Scalar::U32 },
    { "float32", Scalar::F32 },
    { "float64", Scalar::F64 } };
  for (const auto& x : types)
    if (t == x.first)
      return x.second;
  return Scalar::None;
}

struct PlyProperty
{
  std::string name;
  Scalar type = Scalar::None;       // value type
  Scalar count_type = Scalar::None; // None: not a list
};

struct PlyElement
{
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
  int Find(const char* n) const
  {
    for (std::size_t i = 0; i < props.size(); ++i)
      if (props[i].name == n)
        return static_cast<int>(i);
    return -1;
  }
};

enum class PlyFormat
{
  Ascii,
  Little,
  Big
};

// Least bytes one record of an element takes in the file.
std::uint64_t MinRecordBytes(const PlyElement& e, PlyFormat f)
{
  std::uint64_t n = 0;
  for (const auto& p : e.props)
  {
    if (f == PlyFormat::Ascii)
      n += 2; // a digit and a separator
    else
      n += static_cast<std::uint64_t>(SizeOf(p.count_type != Scalar::None ? p.count_type : p.type));
  }
  return n;
}
} // namespace

MeshData ParsePly(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  Cursor c(bytes, name, "PLY");
  const std::string_view magic = c.Line();
  if (magic != "ply")
    c.Fail("not a PLY file (the first line is " + Quote(magic) + ", not 'ply')");
  PlyFormat format = PlyFormat::Ascii;
  bool haveFormat = false;
  std::vector<PlyElement> elements;
  for (;;)
  {
    if (c.AtEnd())
      c.Fail("truncated header (no 'end_header' line)");
    const std::string_view raw = c.Line();
    std::string line(raw);
    Cursor w(line, name, "PLY header");
    const std::string_view key = w.Word();
    if (key.empty() || key == "comment" || key == "obj_info")
      continue;
    if (key == "end_header")
      break;
    if (key == "format")
    {
      const std::string_view f = w.Word();
      if (f == "ascii")
        format = PlyFormat::Ascii;
      else if (f == "binary_little_endian")
        format = PlyFormat::Little;
      else if (f == "binary_big_endian")
        format = PlyFormat::Big;
      else
        c.Fail("unknown PLY format " + Quote(f));
      haveFormat = true;
    }
    else if (key == "element")
    {
      PlyElement e;
      e.name = std::string(w.Word());
      if (e.name.empty())
        c.Fail("an element line without a name");
      e.count = w.Count("element count", std::numeric_limits<std::uint64_t>::max());
      elements.push_back(std::move(e));
    }
    else if (key == "property")
    {
      if (elements.empty())
        c.Fail("a property line before any element line");
      PlyProperty p;
      const std::string_view t = w.Word();
      if (t == "list")
      {
        const std::string_view ct = w.Word(), vt = w.Word();
        p.count_type = PlyType(ct);
        p.type = PlyType(vt);
        if (p.count_type == Scalar::None || p.type == Scalar::None || IsFloat(p.count_type))
          c.Fail("bad list property types in " + Quote(line));
      }
      else
      {
        p.type = PlyType(t);
        if (p.type == Scalar::None)
          c.Fail("unknown property type " + Quote(t));
      }
      p.name = std::string(w.Word());
      if (p.name.empty())
        c.Fail("a property line without a name: " + Quote(line));
      elements.back().props.push_back(std::move(p));
    }
    else
      c.Fail("unknown header line " + Quote(line));
  }
  if (!haveFormat)
    c.Fail("no 'format' line in the header");

  // Every count against the bytes left, before anything is allocated.
  {
    std::uint64_t need = 0;
    const std::uint64_t left = c.Left();
    for (const auto& e : elements)
    {
      const std::uint64_t rec = MinRecordBytes(e, format);
      if (!ProductWithin(e.count, rec, left) || need + e.count * rec > left)
        c.Fail("truncated: element '" + e.name + "' declares " + std::to_string(e.count) +
               " records, more than the " + std::to_string(left) + " bytes after the header hold");
      need += e.count * rec;
    }
  }
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  for (const auto& e : elements)
  {
    if (e.name == "vertex" && !vertex)
      vertex = &e;
    else if (e.name == "face" && !face)
      face = &e;
  }
  if (!vertex)
    c.Fail("no 'vertex' element in the header");
  if (vertex->count > limits.max_vertices)
    c.Fail(std::to_string(vertex->count) + " vertices is over the limit of " +
           std::to_string(limits.max_vertices) + " (--max-vertices)");
  const int px = vertex->Find("x"), py = vertex->Find("y"), pz = vertex->Find("z");
  if (px < 0 || py < 0 || pz < 0)
    c.Fail("the vertex element has no x, y and z properties");
  for (int p : { px, py, pz })
    if (vertex->props[static_cast<std::size_t>(p)].count_type != Scalar::None)
      c.Fail("vertex coordinates must be scalars, not lists");
  const int pn[3] = { vertex->Find("nx"), vertex->Find("ny"), vertex->Find("nz") };
  const bool haveNormals = pn[0] >= 0 && pn[1] >= 0 && pn[2] >= 0;
  const int pc[4] = {
    vertex->Find("red"), vertex->Find("green"), vertex->Find("blue"), vertex->Find("alpha")
  };
  const bool haveColors = pc[0] >= 0 && pc[1] >= 0 && pc[2] >= 0;
  // Texture coordinates, under the names VTK's PLY reader knows.
  int pt[2] = { vertex->Find("u"), vertex->Find("v") };
  if (pt[0] < 0 || pt[1] < 0)
  {
    pt[0] = vertex->Find("texture_u");
    pt[1] = vertex->Find("texture_v");
  }
  if (pt[0] < 0 || pt[1] < 0)
  {
    pt[0] = vertex->Find("s");
    pt[1] = vertex->Find("t");
  }
  const bool haveUv = pt[0] >= 0 && pt[1] >= 0;
  int faceList = -1;
  if (face)
  {
    if (face->count > limits.MaxFaces())
      c.Fail(std::to_string(face->count) + " faces is over the limit of " +
             std::to_string(limits.MaxFaces()));
    faceList = face->Find("vertex_indices");
    if (faceList < 0)
      faceList = face->Find("vertex_index");
    if (faceList < 0 || face->props[static_cast<std::size_t>(faceList)].count_type == Scalar::None)
      c.Fail("the face element has no 'vertex_indices' list");
    if (IsFloat(face->props[static_cast<std::size_t>(faceList)].type))
      c.Fail("face vertex indices must be integers");
  }

  MeshData m;
  const std::size_t nv = static_cast<std::size_t>(vertex->count);
  m.single_precision = true; // VTK's PLY reader keeps float32 points
  m.xyz.resize(3 * nv);
  if (haveNormals)
    m.normals.resize(3 * nv);
  if (haveUv)
    m.uv.resize(2 * nv);
  if (haveColors)
  {
    m.color_components = pc[3] >= 0 ? 4 : 3;
    m.colors.resize(static_cast<std::size_t>(m.color_components) * nv);
  }
  const bool little = format == PlyFormat::Little;
  std::vector<double> values;
  std::vector<std::vector<double>> lists;
  // One record's values: scalars in `values`, lists in `lists`.
  auto readRecord = [&](const PlyElement& e)
  {
    values.resize(e.props.size());
    lists.resize(e.props.size());
    for (std::size_t k = 0; k < e.props.size(); ++k)
    {
      const PlyProperty& p = e.props[k];
      if (p.count_type == Scalar::None)
      {
        values[k] = format == PlyFormat::Ascii ? c.Number("value") : c.Binary(p.type, little);
        continue;
      }
      const double n =
        format == PlyFormat::Ascii ? c.Number("list length") : c.Binary(p.count_type, little);
      const std::uint64_t min =
        format == PlyFormat::Ascii ? 2 : static_cast<std::uint64_t>(SizeOf(p.type));
      if (!(n >= 0) || n != std::floor(n))
        c.Fail("bad list length in element '" + e.name + "'");
      if (n > static_cast<double>(c.Left() / min))
        c.Fail("truncated: a list of " + Num(n) + " values in element '" + e.name +
               "' runs past the end of the file");
      auto& l = lists[k];
      l.resize(static_cast<std::size_t>(n));
      for (auto& v : l)
        v = format == PlyFormat::Ascii ? c.Number("list value") : c.Binary(p.type, little);
    }
  };
  for (const auto& e : elements)
  {
    if (&e == vertex)
    {
      for (std::size_t i = 0; i < nv; ++i)
      {
        readRecord(e);
        double* p = &m.xyz[3 * i];
        // float32, as VTK's reader stores them.
        p[0] = static_cast<float>(values[static_cast<std::size_t>(px)]);
        p[1] = static_cast<float>(values[static_cast<std::size_t>(py)]);
        p[2] = static_cast<float>(values[static_cast<std::size_t>(pz)]);
        CheckFinite(c, p, i);
        if (haveNormals)
          for (int k = 0; k < 3; ++k)
            m.normals[3 * i + static_cast<std::size_t>(k)] =
              static_cast<float>(values[static_cast<std::size_t>(pn[k])]);
        if (haveUv)
          for (int k = 0; k < 2; ++k)
            m.uv[2 * i + static_cast<std::size_t>(k)] =
              static_cast<float>(values[static_cast<std::size_t>(pt[k])]);
        if (haveColors)
          for (int k = 0; k < m.color_components; ++k)
          {
            const double v = values[static_cast<std::size_t>(pc[k])];
            m.colors[static_cast<std::size_t>(m.color_components) * i +
                     static_cast<std::size_t>(k)] =
              static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
          }
      }
    }
    else if (&e == face)
    {
      m.polys.offsets.reserve(static_cast<std::size_t>(e.count) + 1);
      for (std::size_t f = 0; f < e.count; ++f)
      {
        readRecord(e);
        const auto& l = lists[static_cast<std::size_t>(faceList)];
        if (m.polys.conn.size() + l.size() > 3 * limits.MaxFaces())
          c.Fail("more face corners than the limit of " + std::to_string(3 * limits.MaxFaces()));
        for (double v : l)
          m.polys.conn.push_back(CheckedIndex(c, v, nv, "face", f));
        m.polys.offsets.push_back(static_cast<Index>(m.polys.conn.size()));
      }
    }
    else if (!e.props.empty()) // records without properties take no bytes
      for (std::uint64_t i = 0; i < e.count; ++i)
        readRecord(e);
  }
  return m;
}

// --- Legacy VTK -----------------------------------------------------------------

namespace
{
Scalar VtkType(std::string_view t)
{
  static const std::pair<const char*, Scalar> types[] = { { "unsigned_char", Scalar::U8 },
    { "char", Scalar::I8 },
    { "signed_char", Scalar::I8 },
    { "unsigned_short", Scalar::U16 },
    { "short", Scalar::I16 },
    { "unsigned_int", Scalar::U32 },
    { "int", Scalar::I32 },
    { "unsigned_long", Scalar::U64 },
    { "long", Scalar::I64 },
    { "float", Scalar::F32 },
    { "double", Scalar::F64 },
    { "vtkIdType", Scalar::I32 }, // written as 32-bit ints in binary files
    { "vtktypeint64", Scalar::I64 },
    { "vtktypeuint64", Scalar::U64 },
    { "vtktypeint32", Scalar::I32 },
    { "vtktypeuint32", Scalar::U32 } };
  for (const auto& x : types)
    if (t == x.first)
      return x.second;
  return Scalar::None;
}

class LegacyParser
{
public:
  LegacyParser(const std::string& bytes, const std::string& name, const ReadLimits& limits)
    : C(bytes, name, "legacy VTK")
    , Limits(limits)
  {
  }

  MeshData Parse()
  {
    const std::string_view head = C.Line();
    if (head.rfind("# vtk DataFile Version", 0) != 0)
      C.Fail("not a legacy VTK file (no '# vtk DataFile Version' line)");
    C.Line(); // title
    const std::string mode = Upper(C.Word());
    if (mode == "BINARY")
      BinaryMode = true;
    else if (mode != "ASCII")
      C.Fail("expected ASCII or BINARY, got " + Quote(mode));
    if (Upper(C.Word()) != "DATASET")
      C.Fail("no DATASET line");
    const std::string type = Upper(C.Word());
    if (type != "POLYDATA")
      C.Fail("not a legacy VTK polydata file (DATASET " + type + ")");
    C.EndOfLine();
    MeshData m;
    bool havePoints = false;
    for (;;)
    {
      const std::string key = Upper(C.Word());
      if (key.empty())
        break;
      if (key == "POINTS")
      {
        if (havePoints)
          C.Fail("a second POINTS section");
        ReadPoints(m);
        havePoints = true;
      }
      else if (key == "VERTICES" || key == "LINES" || key == "POLYGONS" || key == "TRIANGLE_STRIPS")
      {
        if (!havePoints)
          C.Fail(key + " before POINTS");
        CellList& cells = key == "VERTICES"   ? m.verts
                          : key == "LINES"    ? m.lines
                          : key == "POLYGONS" ? m.polys
                                              : m.strips;
        if (cells.size() > 0)
          C.Fail("a second " + key + " section");
        ReadCells(cells, key, m.num_points());
      }
      else if (key == "FIELD")
        SkipField();
      else if (key == "POINT_DATA" || key == "CELL_DATA")
        SkipAttributes(key);
      else if (key == "METADATA")
        SkipMetadata();
      else
        C.Fail("unexpected keyword " + Quote(key));
    }
    if (!havePoints)
      C.Fail("no POINTS section");
    return m;
  }

private:
  static std::string Upper(std::string_view s)
  {
    std::string u(s);
    for (char& ch : u)
      ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return u;
  }

  Scalar Type(const char* what)
  {
    const std::string_view t = C.Word();
    const Scalar s = VtkType(t);
    if (s == Scalar::None)
      C.Fail(std::string("unknown ") + what + " type " + Quote(t));
    return s;
  }

  // n values of type t ahead: at least that many bytes must be left.
  void Need(std::uint64_t n, Scalar t, const char* what)
  {
    const std::uint64_t each = BinaryMode ? static_cast<std::uint64_t>(SizeOf(t)) : 2;
    if (!ProductWithin(n, each, C.Left()))
      C.Fail(std::string("truncated: ") + what + " declares " + std::to_string(n) +
             " values, more than the file holds");
  }

  double Value(Scalar t, const char* what)
  {
    return BinaryMode ? C.Binary(t, false) : C.Number(what);
  }

  void ReadPoints(MeshData& m)
  {
    const std::uint64_t n = C.Count("point count", Limits.max_vertices);
    const Scalar t = Type("point");
    Need(3 * n, t, "POINTS");
    if (BinaryMode)
      C.EndOfLine();
    m.single_precision = t == Scalar::F32;
    m.xyz.resize(3 * static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < n; ++i)
    {
      double* p = &m.xyz[3 * i];
      // One value at a time: GCC 12's SLP vectorizer (-O3) dropped the
      // float rounding of a separate loop over the three stored values.
      for (int k = 0; k < 3; ++k)
      {
        const double v = Value(t, "point coordinate");
        p[k] = m.single_precision ? static_cast<double>(static_cast<float>(v)) : v;
      }
      CheckFinite(C, p, i);
    }
  }

  void ReadCells(CellList& cells, const std::string& key, std::size_t np)
  {
    const std::uint64_t maxEntries = 4 * Limits.MaxFaces();
    const std::uint64_t a = C.Count("cell count", maxEntries);
    const std::uint64_t b = C.Count("cell size", maxEntries);
    // Version 5 layout: "KEY offsets connectivity", then OFFSETS and
    // CONNECTIVITY arrays.
    const std::size_t mark = C.Position();
    const std::string next = Upper(C.Word());
    if (next == "OFFSETS")
    {
      const Scalar ot = Type("offsets");
      if (IsFloat(ot))
        C.Fail("OFFSETS must be integers");
      Need(a, ot, "OFFSETS");
      if (BinaryMode)
        C.EndOfLine();
      if (a == 0)
        C.Fail(key + ": an empty OFFSETS array");
      std::vector<Index> offsets(static_cast<std::size_t>(a));
      for (std::size_t i = 0; i < a; ++i)
      {
        const double v = Value(ot, "offset");
        if (!(v >= 0) || v != std::floor(v) || v > static_cast<double>(b) || (i == 0 && v != 0) ||
            (i > 0 && v < static_cast<double>(offsets[i - 1])))
          C.Fail(key + ": offset " + std::to_string(i) + " is out of order or out of range");
        offsets[i] = static_cast<Index>(v);
      }
      if (static_cast<std::uint64_t>(offsets.back()) != b)
        C.Fail(key + ": the last offset is not the connectivity size");
      if (Upper(C.Word()) != "CONNECTIVITY")
        C.Fail(key + ": OFFSETS without CONNECTIVITY");
      const Scalar ct = Type("connectivity");
      if (IsFloat(ct))
        C.Fail("CONNECTIVITY must be integers");
      Need(b, ct, "CONNECTIVITY");
      if (BinaryMode)
        C.EndOfLine();
      cells.conn.resize(static_cast<std::size_t>(b));
      for (std::size_t i = 0; i < b; ++i)
        cells.conn[i] = CheckedIndex(C, Value(ct, "vertex index"), np, "a cell", i);
      cells.offsets = std::move(offsets);
      return;
    }
    // Old layout: "KEY ncells size", then per cell its count and its ids.
    RewindTo(mark);
    Need(b, Scalar::I32, key.c_str());
    if (BinaryMode)
      C.EndOfLine();
    cells.offsets.reserve(static_cast<std::size_t>(a) + 1);
    cells.conn.reserve(static_cast<std::size_t>(b - std::min(a, b)));
    std::uint64_t used = 0;
    for (std::size_t cidx = 0; cidx < a; ++cidx)
    {
      const double n = Value(Scalar::I32, "cell size");
      // Compared as doubles first: a cast of a huge value is undefined.
      if (!(n >= 0) || n != std::floor(n) || n > static_cast<double>(b) ||
          used + 1 + static_cast<std::uint64_t>(n) > b)
        C.Fail(key + ": cell " + std::to_string(cidx) + " does not fit the declared size " +
               std::to_string(b));
      used += 1 + static_cast<std::uint64_t>(n);
      for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(n); ++k)
        cells.conn.push_back(CheckedIndex(C, Value(Scalar::I32, "vertex index"), np, "cell", cidx));
      cells.offsets.push_back(static_cast<Index>(cells.conn.size()));
    }
    if (used != b)
      C.Fail(key + ": the cells use " + std::to_string(used) + " of the declared size " +
             std::to_string(b));
  }

  void RewindTo(std::size_t pos) { C.Seek(pos); }

  // Numeric data arrays, and strings in the writer's encodings.
  void SkipArray(Scalar t, std::uint64_t n, const char* what)
  {
    Need(n, t, what);
    if (BinaryMode)
    {
      C.EndOfLine();
      C.Skip(static_cast<std::size_t>(n) * static_cast<std::size_t>(SizeOf(t)));
    }
    else
      for (std::uint64_t i = 0; i < n; ++i)
        C.Number(what);
  }
  void SkipStrings(std::uint64_t n)
  {
    if (!ProductWithin(n, 1, C.Left()))
      C.Fail("truncated string array");
    C.EndOfLine();
    for (std::uint64_t i = 0; i < n; ++i)
    {
      if (!BinaryMode)
      {
        if (C.AtEnd())
          C.Fail("truncated string array");
        C.Line();
        continue;
      }
      // Length prefix: the top two bits of the first byte give its size.
      if (C.Left() < 1)
        C.Fail("truncated string array");
      const unsigned char h = *C.Here();
      const int bytes = h >= 0xC0 ? 1 : h >= 0x80 ? 2 : h >= 0x40 ? 4 : 8;
      if (C.Left() < static_cast<std::size_t>(bytes))
        C.Fail("truncated string array");
      std::uint64_t len = h & 0x3F;
      for (int k = 1; k < bytes; ++k)
        len = (len << 8) | C.Here()[k];
      C.Skip(static_cast<std::size_t>(bytes));
      if (len > C.Left())
        C.Fail("truncated string array");
      C.Skip(static_cast<std::size_t>(len));
    }
  }

  void SkipTyped(std::string_view type, std::uint64_t n, const char* what)
  {
    if (type == "string" || type == "utf8_string" || type == "vtkstring")
      return SkipStrings(n);
    if (type == "bit")
    {
      if (BinaryMode)
      {
        C.EndOfLine();
        C.Skip(static_cast<std::size_t>((n + 7) / 8));
      }
      else
        SkipArray(Scalar::U8, n, what);
      return;
    }
    const Scalar s = VtkType(type);
    if (s == Scalar::None)
      C.Fail(std::string("unknown ") + what + " type " + Quote(type));
    SkipArray(s, n, what);
  }

  void SkipField()
  {
    C.Word(); // field name
    const std::uint64_t arrays = C.Count("field array count", 1 << 20);
    for (std::uint64_t a = 0; a < arrays; ++a)
    {
      const std::string_view arrayName = C.Word();
      if (arrayName.empty())
        C.Fail("truncated FIELD");
      if (arrayName == "NULL_ARRAY")
        continue;
      const std::uint64_t comps = C.Count("component count", 1 << 16);
      const std::uint64_t tuples = C.Count("tuple count", 4 * Limits.MaxFaces());
      const std::string type(C.Word());
      if (!ProductWithin(comps, tuples, 16 * Limits.MaxFaces()))
        C.Fail("a FIELD array larger than the limits");
      SkipTyped(type, comps * tuples, "field value");
      SkipOptionalMetadata();
    }
  }

  void SkipOptionalMetadata()
  {
    const std::size_t at = C.Position();
    if (Upper(C.Word()) == "METADATA")
      SkipMetadata();
    else
      RewindTo(at);
  }

  void SkipMetadata()
  {
    C.EndOfLine();
    // Lines up to the next empty one.
    while (!C.AtEnd())
      if (C.Line().empty())
        break;
  }

  void SkipAttributes(const std::string& key)
  {
    const std::uint64_t n = C.Count("attribute count", 4 * Limits.MaxFaces());
    for (;;)
    {
      const std::size_t at = C.Position();
      const std::string a = Upper(C.Word());
      if (a.empty())
        return;
      if (a == "SCALARS")
      {
        C.Word();
        const std::string type(C.Word());
        // Optional component count, then an optional LOOKUP_TABLE line.
        std::uint64_t comps = 1;
        std::size_t here = C.Position();
        std::string w(C.Word());
        if (!w.empty() && std::isdigit(static_cast<unsigned char>(w[0])))
        {
          comps = C.ParseCount(w, "component count", 4);
          here = C.Position();
          w = std::string(C.Word());
        }
        if (Upper(w) == "LOOKUP_TABLE")
          C.Word();
        else
          RewindTo(here);
        SkipTyped(type, comps * n, "scalar");
      }
      else if (a == "COLOR_SCALARS")
      {
        C.Word();
        const std::uint64_t comps = C.Count("component count", 4);
        SkipTyped(BinaryMode ? "unsigned_char" : "float", comps * n, "colour");
      }
      else if (a == "LOOKUP_TABLE")
      {
        C.Word();
        const std::uint64_t size = C.Count("lookup table size", 1 << 24);
        SkipTyped(BinaryMode ? "unsigned_char" : "float", 4 * size, "lookup table entry");
      }
      else if (a == "VECTORS" || a == "NORMALS")
      {
        C.Word();
        SkipTyped(std::string(C.Word()), 3 * n, "vector");
      }
      else if (a == "TEXTURE_COORDINATES")
      {
        C.Word();
        const std::uint64_t dim = C.Count("dimension", 3);
        SkipTyped(std::string(C.Word()), dim * n, "texture coordinate");
      }
      else if (a == "TENSORS" || a == "TENSORS6")
      {
        C.Word();
        SkipTyped(std::string(C.Word()), (a == "TENSORS" ? 9 : 6) * n, "tensor");
      }
      else if (a == "GLOBAL_IDS" || a == "PEDIGREE_IDS" || a == "EDGE_FLAGS")
      {
        C.Word();
        SkipTyped(std::string(C.Word()), n, "id");
      }
      else if (a == "FIELD")
        SkipField();
      else if (a == "METADATA")
        SkipMetadata();
      else
      {
        // The next section (POINT_DATA after CELL_DATA, ...).
        RewindTo(at);
        (void)key;
        return;
      }
      SkipOptionalMetadata();
    }
  }

  Cursor C;
  const ReadLimits& Limits;
  bool BinaryMode = false;
};
} // namespace

MeshData ParseLegacyVtk(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  return LegacyParser(bytes, name, limits).Parse();
}

// --- STL -------------------------------------------------------------------------

namespace
{
struct FloatKey
{
  float v[3];
  bool operator==(const FloatKey& o) const { return std::memcmp(v, o.v, sizeof v) == 0; }
};
struct FloatKeyHash
{
  std::size_t operator()(const FloatKey& k) const
  {
    std::uint32_t b[3];
    std::memcpy(b, k.v, sizeof b);
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint32_t x : b)
      h = (h ^ x) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

// Merges equal points in order of first use and keeps the triangles that
// stay non-degenerate.
class StlBuilder
{
public:
  StlBuilder(MeshData& m, const Cursor& c)
    : M(m)
    , C(c)
  {
    M.single_precision = true;
  }
  void Triangle(const float (&p)[3][3])
  {
    Index id[3];
    for (int k = 0; k < 3; ++k)
    {
      FloatKey key{ { p[k][0], p[k][1], p[k][2] } };
      if (!std::isfinite(key.v[0]) || !std::isfinite(key.v[1]) || !std::isfinite(key.v[2]))
        C.Fail("triangle " + std::to_string(Triangles) + " has a non-finite coordinate");
      auto [it, added] = Ids.emplace(key, static_cast<Index>(M.num_points()));
      if (added)
        for (float v : key.v)
          M.xyz.push_back(v);
      id[k] = it->second;
    }
    ++Triangles;
    if (id[0] == id[1] || id[1] == id[2] || id[0] == id[2])
      return;
    M.polys.conn.insert(M.polys.conn.end(), id, id + 3);
    M.polys.offsets.push_back(static_cast<Index>(M.polys.conn.size()));
  }

private:
  MeshData& M;
  const Cursor& C;
  std::unordered_map<FloatKey, Index, FloatKeyHash> Ids;
  std::size_t Triangles = 0;
};
} // namespace

MeshData ParseStl(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  MeshData m;
  // Binary: exactly 84 + 50 n bytes. A binary file's header may begin
  // with "solid" too, so the size decides first.
  if (bytes.size() >= 84)
  {
    std::uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4); // little-endian on every platform we build for
    if (84 + 50ull * n == bytes.size())
    {
      Cursor c(bytes, name, "binary STL");
      if (n > limits.MaxFaces())
        c.Fail(std::to_string(n) + " triangles is over the limit of " +
               std::to_string(limits.MaxFaces()));
      c.Skip(84);
      StlBuilder b(m, c);
      for (std::uint32_t t = 0; t < n; ++t)
      {
        c.Skip(12); // normal
        float p[3][3];
        for (auto& v : p)
          for (float& x : v)
            x = static_cast<float>(c.Binary(Scalar::F32, true));
        c.Skip(2);
        b.Triangle(p);
        if (m.num_points() > limits.max_vertices)
          c.Fail("more vertices than the limit of " + std::to_string(limits.max_vertices));
      }
      return m;
    }
  }
  Cursor c(bytes, name, "STL");
  const std::string_view first = c.Word();
  if (first != "solid")
  {
    if (bytes.size() >= 84)
    {
      std::uint32_t n;
      std::memcpy(&n, bytes.data() + 80, 4);
      throw InputError(name + ": a binary STL file must hold 84 + 50 x " + std::to_string(n) +
                       " = " + std::to_string(84 + 50ull * n) + " bytes, this one holds " +
                       std::to_string(bytes.size()) + " (truncated or not STL)");
    }
    c.Fail("not an STL file (too short for binary STL, and no 'solid' keyword)");
  }
  c.Line(); // solid name
  StlBuilder b(m, c);
  for (;;)
  {
    const std::string_view w = c.Word();
    if (w.empty())
      c.Fail("truncated: no 'endsolid'");
    if (w == "endsolid")
    {
      c.Line();
      // Several solids may follow one another.
      const std::string_view more = c.Word();
      if (more.empty())
        break;
      if (more != "solid")
        c.Fail("unexpected " + Quote(more) + " after 'endsolid'");
      c.Line();
      continue;
    }
    if (w != "facet")
      c.Fail("expected 'facet', got " + Quote(w));
    if (c.Word() != "normal")
      c.Fail("expected 'normal' after 'facet'");
    for (int k = 0; k < 3; ++k)
      c.Number("normal component");
    if (c.Word() != "outer" || c.Word() != "loop")
      c.Fail("expected 'outer loop'");
    float p[3][3];
    for (auto& v : p)
    {
      if (c.Word() != "vertex")
        c.Fail("expected 'vertex' (an STL facet has exactly 3)");
      for (float& x : v)
        x = static_cast<float>(c.Number("vertex coordinate"));
    }
    if (c.Word() != "endloop")
      c.Fail("expected 'endloop'");
    if (c.Word() != "endfacet")
      c.Fail("expected 'endfacet'");
    b.Triangle(p);
    if (m.polys.size() > limits.MaxFaces() || m.num_points() > limits.max_vertices)
      c.Fail("more triangles or vertices than the limits");
  }
  return m;
}

// --- OBJ pre-pass -------------------------------------------------------------------

void CheckObj(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  // First the vertex count, so that face indices can be checked.
  std::uint64_t nv = 0;
  auto lines = [&](auto&& fn)
  {
    const char* p = bytes.data();
    const char* e = p + bytes.size();
    std::size_t lineNo = 0;
    while (p < e)
    {
      const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(e - p)));
      const char* le = nl ? nl : e;
      ++lineNo;
      const char* q = p;
      while (q < le && (*q == ' ' || *q == '\t'))
        ++q;
      fn(q, le, lineNo);
      p = le + 1;
    }
  };
  auto fail = [&](std::size_t lineNo, const std::string& what)
  { throw InputError(name + ": line " + std::to_string(lineNo) + ": " + what); };
  lines(
    [&](const char* q, const char* le, std::size_t lineNo)
    {
      if (le - q < 2 || q[0] != 'v' || (q[1] != ' ' && q[1] != '\t'))
        return;
      if (++nv > limits.max_vertices)
        fail(lineNo, "more vertices than the limit of " + std::to_string(limits.max_vertices));
      q += 2;
      for (int c = 0; c < 3; ++c)
      {
        while (q < le && (*q == ' ' || *q == '\t'))
          ++q;
        double v;
        auto r = std::from_chars(q, le, v);
        if (r.ec != std::errc() || !std::isfinite(v))
          fail(lineNo, "vertex coordinate is not a finite number");
        q = r.ptr;
      }
    });
  std::uint64_t corners = 0;
  lines(
    [&](const char* q, const char* le, std::size_t lineNo)
    {
      if (le - q < 2 || (q[0] != 'f' && q[0] != 'l' && q[0] != 'p') ||
          (q[1] != ' ' && q[1] != '\t'))
        return;
      q += 2;
      for (;;)
      {
        while (q < le && (*q == ' ' || *q == '\t' || *q == '\r'))
          ++q;
        if (q >= le)
          break;
        // v, v/vt, v//vn or v/vt/vn: each index a nonzero integer in range.
        for (int part = 0; part < 3 && q < le && *q != ' ' && *q != '\t' && *q != '\r'; ++part)
        {
          if (*q == '/')
          {
            ++q;
            continue;
          }
          long long idx = 0;
          auto r = std::from_chars(q, le, idx);
          if (r.ec != std::errc())
            fail(lineNo, "bad face index");
          if (part == 0 && (idx == 0 || (idx > 0 && static_cast<std::uint64_t>(idx) > nv) ||
                             (idx < 0 && static_cast<std::uint64_t>(-(idx + 1)) >= nv)))
            fail(lineNo,
              "face index " + std::to_string(idx) + " is outside the " + std::to_string(nv) +
                " vertices");
          q = r.ptr;
          if (q < le && *q == '/')
            ++q;
        }
        if (++corners > 3 * limits.MaxFaces())
          fail(lineNo, "more face corners than the limit");
      }
    });
}

void CheckXmlDepth(const std::string& bytes, const std::string& name, int max_depth)
{
  // Up to the appended data block, whose raw bytes are not XML.
  std::size_t end = bytes.find("<AppendedData");
  if (end == std::string::npos)
    end = bytes.size();
  int depth = 0;
  for (std::size_t i = 0; i < end; ++i)
  {
    if (bytes[i] != '<')
      continue;
    const char n = i + 1 < end ? bytes[i + 1] : '\0';
    if (n == '?' || n == '!')
      continue; // declarations and comments
    if (n == '/')
    {
      --depth;
      continue;
    }
    // An element that is not self-closing opens a level.
    const std::size_t close = bytes.find('>', i);
    if (close == std::string::npos || close > end)
      break;
    if (bytes[close - 1] != '/')
      if (++depth > max_depth)
        throw InputError(name + ": XML elements nested more than " + std::to_string(max_depth) +
                         " deep (not a VTK polydata file)");
    i = close;
  }
}

namespace
{
struct XmlTag
{
  std::string name;
  std::map<std::string, std::string> attrs;
  std::size_t begin = 0, end = 0; // '<' and one past '>'
  bool closing = false, self_closing = false;
};

// The tags of the XML part, in order (declarations and comments skipped).
std::vector<XmlTag> XmlTags(const std::string& b, std::size_t end, const std::string& name)
{
  std::vector<XmlTag> tags;
  for (std::size_t i = b.find('<'); i != std::string::npos && i < end; i = b.find('<', i))
  {
    if (b.compare(i, 4, "<!--") == 0)
    {
      const std::size_t c = b.find("-->", i);
      i = c == std::string::npos ? end : c + 3;
      continue;
    }
    const std::size_t close = b.find('>', i);
    if (close == std::string::npos || close >= end)
      throw InputError(name + ": XML tag not closed (truncated or not a VTK XML file)");
    XmlTag t;
    t.begin = i;
    t.end = close + 1;
    std::size_t p = i + 1;
    if (b[p] == '?' || b[p] == '!')
    {
      i = close + 1;
      continue;
    }
    if (b[p] == '/')
    {
      t.closing = true;
      ++p;
    }
    const std::size_t n0 = p;
    while (p < close && !std::isspace(static_cast<unsigned char>(b[p])) && b[p] != '/')
      ++p;
    t.name = b.substr(n0, p - n0);
    t.self_closing = b[close - 1] == '/';
    // name="value" pairs.
    while (p < close)
    {
      while (p < close && (std::isspace(static_cast<unsigned char>(b[p])) || b[p] == '/'))
        ++p;
      const std::size_t a0 = p;
      while (p < close && b[p] != '=' && !std::isspace(static_cast<unsigned char>(b[p])))
        ++p;
      const std::string key = b.substr(a0, p - a0);
      while (p < close && b[p] != '"' && b[p] != '\'')
        ++p;
      if (p >= close)
        break;
      const char q = b[p++];
      const std::size_t v0 = p;
      while (p < close && b[p] != q)
        ++p;
      t.attrs[key] = b.substr(v0, p - v0);
      ++p;
    }
    tags.push_back(std::move(t));
    i = close + 1;
  }
  return tags;
}

std::uint64_t Attr(const XmlTag& t, const char* key, const std::string& name)
{
  auto it = t.attrs.find(key);
  if (it == t.attrs.end())
    return 0;
  std::uint64_t v = 0;
  const std::string& s = it->second;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw InputError(name + ": " + t.name + " " + key + "=\"" + s.substr(0, 30) +
                     "\" is not a non-negative integer");
  return v;
}

// Decodes up to `want` bytes of base64 text from `at` (whitespace skipped).
std::string Base64Prefix(const std::string& b, std::size_t at, std::size_t stop, std::size_t want)
{
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (std::size_t i = at; i < stop && out.size() < want; ++i)
  {
    const int v = Base64Value(b[i]);
    if (v < 0)
    {
      if (b[i] == '=' || b[i] == '<')
        break;
      continue;
    }
    acc = (acc << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8)
    {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}
} // namespace

void CheckVtp(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  CheckXmlDepth(bytes, name);
  const std::size_t appendedTag = bytes.find("<AppendedData");
  const std::size_t xmlEnd = appendedTag == std::string::npos ? bytes.size() : appendedTag;
  const std::vector<XmlTag> tags = XmlTags(bytes, xmlEnd, name);
  bool compressed = false, littleEndian = true;
  int word = 4; // header_type UInt32
  for (const auto& t : tags)
    if (t.name == "VTKFile" && !t.closing)
    {
      compressed = t.attrs.count("compressor") && !t.attrs.at("compressor").empty();
      if (t.attrs.count("header_type"))
      {
        const std::string& h = t.attrs.at("header_type");
        if (h == "UInt64")
          word = 8;
        else if (h != "UInt32")
          throw InputError(name + ": unsupported header_type '" + h.substr(0, 20) + "'");
      }
      if (t.attrs.count("byte_order"))
        littleEndian = t.attrs.at("byte_order") != "BigEndian";
    }
  // A generous cap on one array's decoded size: 64 bytes per allowed vertex.
  const std::uint64_t cap = std::max<std::uint64_t>(64ull << 20, 64 * limits.max_vertices);
  for (const auto& t : tags)
    if (t.name == "Piece" && !t.closing)
    {
      if (Attr(t, "NumberOfPoints", name) > limits.max_vertices)
        throw InputError(name + ": a Piece declares " +
                         std::to_string(Attr(t, "NumberOfPoints", name)) +
                         " points, over the limit of " + std::to_string(limits.max_vertices) +
                         " (--max-vertices)");
      for (const char* k : { "NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys" })
        if (Attr(t, k, name) > limits.MaxFaces())
          throw InputError(name + ": a Piece declares " + std::to_string(Attr(t, k, name)) + " " +
                           std::string(k + 8) + ", over the limit of " +
                           std::to_string(limits.MaxFaces()));
    }
  // The appended block: raw bytes or base64 after its '_'.
  std::size_t dataStart = std::string::npos;
  bool appendedBase64 = false;
  if (appendedTag != std::string::npos)
  {
    const std::size_t gt = bytes.find('>', appendedTag);
    const std::size_t us = gt == std::string::npos ? gt : bytes.find('_', gt);
    if (us == std::string::npos)
      throw InputError(name + ": AppendedData without its '_' marker (truncated)");
    dataStart = us + 1;
    const std::string tag = bytes.substr(appendedTag, gt - appendedTag);
    appendedBase64 = tag.find("base64") != std::string::npos;
  }
  auto word_at = [&](const std::string& h, std::size_t k) -> std::uint64_t
  {
    std::uint64_t v = 0;
    for (int i = 0; i < word; ++i)
    {
      const int byte = littleEndian ? word - 1 - i : i;
      v = (v << 8) | static_cast<unsigned char>(
                       h[k * static_cast<std::size_t>(word) + static_cast<std::size_t>(byte)]);
    }
    return v;
  };
  for (std::size_t ti = 0; ti < tags.size(); ++ti)
  {
    const XmlTag& t = tags[ti];
    if ((t.name != "DataArray" && t.name != "Array") || t.closing)
      continue;
    const std::string format = t.attrs.count("format") ? t.attrs.at("format") : "ascii";
    if (format == "ascii")
      continue;
    // The header's bytes, and how many bytes of data follow it.
    std::string header;
    std::uint64_t avail = 0;
    const std::size_t need =
      compressed ? 3 * static_cast<std::size_t>(word) : static_cast<std::size_t>(word);
    std::size_t at = 0, stop = 0;
    bool base64 = true;
    if (format == "binary")
    {
      at = t.end;
      stop = bytes.find(t.name == "Array" ? "</Array" : "</DataArray", at);
      if (stop == std::string::npos || stop > xmlEnd)
        throw InputError(name + ": a binary DataArray is not closed");
    }
    else if (format == "appended")
    {
      if (dataStart == std::string::npos)
        throw InputError(name + ": an appended DataArray but no AppendedData");
      const std::uint64_t off = Attr(t, "offset", name);
      if (off >= bytes.size() - dataStart)
        throw InputError(name + ": a DataArray's offset " + std::to_string(off) +
                         " lies past the end of the appended data");
      at = dataStart + static_cast<std::size_t>(off);
      stop = bytes.size();
      base64 = appendedBase64;
    }
    else
      throw InputError(name + ": unknown DataArray format '" + format.substr(0, 20) + "'");
    auto take = [&](std::size_t n) {
      return base64 ? Base64Prefix(bytes, at, stop, n) : bytes.substr(at, std::min(n, stop - at));
    };
    header = take(need);
    if (header.size() < need)
      throw InputError(name + ": a DataArray's header is truncated");
    // Bytes of data the file can still hold after this header (base64
    // holds 3 per 4 characters).
    avail = base64 ? (stop - at) / 4 * 3 : stop - at;
    if (!compressed)
    {
      const std::uint64_t length = word_at(header, 0);
      if (length > avail || length > cap)
        throw InputError(name + ": a DataArray declares " + std::to_string(length) +
                         " bytes, more than the file holds or the limits allow");
      continue;
    }
    const std::uint64_t blocks = word_at(header, 0);
    const std::uint64_t blockSize = word_at(header, 1);
    const std::uint64_t lastSize = word_at(header, 2);
    if (blocks > avail / static_cast<std::uint64_t>(word))
      throw InputError(name + ": a compressed DataArray declares " + std::to_string(blocks) +
                       " blocks, more than the file holds (corrupt header)");
    if (lastSize > blockSize || (blocks > 0 && !ProductWithin(blocks, blockSize, cap)))
      throw InputError(name + ": a compressed DataArray declares more data than the limits allow");
    header = take(need + static_cast<std::size_t>(blocks) * static_cast<std::size_t>(word));
    if (header.size() < need + blocks * static_cast<std::uint64_t>(word))
      throw InputError(name + ": a compressed DataArray's block table is truncated");
    std::uint64_t total = 0;
    for (std::uint64_t k = 0; k < blocks; ++k)
    {
      const std::uint64_t c = word_at(header, 3 + static_cast<std::size_t>(k));
      if (c > avail || total + c > avail)
        throw InputError(name + ": a compressed DataArray's blocks run past the end of the file");
      total += c;
    }
  }
}
} // namespace meshmark
