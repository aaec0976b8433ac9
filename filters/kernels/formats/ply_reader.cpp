// SPDX-License-Identifier: GPL-3.0-or-later
// PLY: ASCII and binary of either byte order (mesh_readers.h).
#include "formats/mesh_readers.h"

#include "formats/byte_cursor.h"
#include "formats/text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meshmark
{
using namespace parse;

namespace
{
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

namespace
{
struct PlyHeader
{
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
};

// One "property" line's types and name.
PlyProperty ReadPlyProperty(const ByteCursor& c, ByteCursor& w, const std::string& line)
{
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
  return p;
}

// The header, up to and including its "end_header" line.
PlyHeader ReadPlyHeader(ByteCursor& c, const std::string& name)
{
  const std::string_view magic = c.Line();
  if (magic != "ply")
    c.Fail("not a PLY file (the first line is " + Quote(magic) + ", not 'ply')");
  PlyHeader h;
  bool haveFormat = false;
  for (;;)
  {
    if (c.AtEnd())
      c.Fail("truncated header (no 'end_header' line)");
    const std::string_view raw = c.Line();
    std::string line(raw);
    ByteCursor w(line, name, "PLY header");
    const std::string_view key = w.Word();
    if (key.empty() || key == "comment" || key == "obj_info")
      continue;
    if (key == "end_header")
      break;
    if (key == "format")
    {
      const std::string_view f = w.Word();
      if (f == "ascii")
        h.format = PlyFormat::Ascii;
      else if (f == "binary_little_endian")
        h.format = PlyFormat::Little;
      else if (f == "binary_big_endian")
        h.format = PlyFormat::Big;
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
      h.elements.push_back(std::move(e));
    }
    else if (key == "property")
    {
      if (h.elements.empty())
        c.Fail("a property line before any element line");
      h.elements.back().props.push_back(ReadPlyProperty(c, w, line));
    }
    else
      c.Fail("unknown header line " + Quote(line));
  }
  if (!haveFormat)
    c.Fail("no 'format' line in the header");
  // Every count against the bytes left, before anything is allocated.
  std::uint64_t need = 0;
  const std::uint64_t left = c.Left();
  for (const auto& e : h.elements)
  {
    const std::uint64_t rec = MinRecordBytes(e, h.format);
    if (!ProductWithin(e.count, rec, left) || need + e.count * rec > left)
      c.Fail("truncated: element '" + e.name + "' declares " + std::to_string(e.count) +
             " records, more than the " + std::to_string(left) + " bytes after the header hold");
    need += e.count * rec;
  }
  return h;
}

// Where the kept values are: the vertex and face elements, and the
// properties' indices in them (-1: absent).
struct PlyLayout
{
  const PlyElement* vertex = nullptr;
  const PlyElement* face = nullptr;
  int px = -1, py = -1, pz = -1;
  int pn[3] = { -1, -1, -1 };
  int pc[4] = { -1, -1, -1, -1 };
  int pt[2] = { -1, -1 };
  int faceList = -1;
  bool HaveNormals() const { return pn[0] >= 0 && pn[1] >= 0 && pn[2] >= 0; }
  bool HaveColors() const { return pc[0] >= 0 && pc[1] >= 0 && pc[2] >= 0; }
  bool HaveUv() const { return pt[0] >= 0 && pt[1] >= 0; }
};

PlyLayout FindPlyLayout(const ByteCursor& c, const PlyHeader& h, const ReadLimits& limits)
{
  PlyLayout l;
  for (const auto& e : h.elements)
  {
    if (e.name == "vertex" && !l.vertex)
      l.vertex = &e;
    else if (e.name == "face" && !l.face)
      l.face = &e;
  }
  const PlyElement* vertex = l.vertex;
  if (!vertex)
    c.Fail("no 'vertex' element in the header");
  if (vertex->count > limits.max_vertices)
    c.Fail(std::to_string(vertex->count) + " vertices is over the limit of " +
           std::to_string(limits.max_vertices) + " (--max-vertices)");
  l.px = vertex->Find("x");
  l.py = vertex->Find("y");
  l.pz = vertex->Find("z");
  if (l.px < 0 || l.py < 0 || l.pz < 0)
    c.Fail("the vertex element has no x, y and z properties");
  for (int p : { l.px, l.py, l.pz })
    if (vertex->props[static_cast<std::size_t>(p)].count_type != Scalar::None)
      c.Fail("vertex coordinates must be scalars, not lists");
  const char* normals[3] = { "nx", "ny", "nz" };
  for (int k = 0; k < 3; ++k)
    l.pn[k] = vertex->Find(normals[k]);
  const char* colors[4] = { "red", "green", "blue", "alpha" };
  for (int k = 0; k < 4; ++k)
    l.pc[k] = vertex->Find(colors[k]);
  // Texture coordinates, under the names VTK's PLY reader knows.
  const char* uv[3][2] = { { "u", "v" }, { "texture_u", "texture_v" }, { "s", "t" } };
  for (const auto& names : uv)
  {
    l.pt[0] = vertex->Find(names[0]);
    l.pt[1] = vertex->Find(names[1]);
    if (l.HaveUv())
      break;
  }
  if (const PlyElement* face = l.face)
  {
    if (face->count > limits.MaxFaces())
      c.Fail(std::to_string(face->count) + " faces is over the limit of " +
             std::to_string(limits.MaxFaces()));
    l.faceList = face->Find("vertex_indices");
    if (l.faceList < 0)
      l.faceList = face->Find("vertex_index");
    if (l.faceList < 0 ||
        face->props[static_cast<std::size_t>(l.faceList)].count_type == Scalar::None)
      c.Fail("the face element has no 'vertex_indices' list");
    if (IsFloat(face->props[static_cast<std::size_t>(l.faceList)].type))
      c.Fail("face vertex indices must be integers");
  }
  return l;
}

// Reads one record of an element at a time: its scalars in `values`, its
// lists in `lists`, by property index.
class PlyRecords
{
public:
  PlyRecords(ByteCursor& c, PlyFormat format)
    : C(c)
    , Format(format)
    , Little(format == PlyFormat::Little)
  {
  }
  void Read(const PlyElement& e)
  {
    values.resize(e.props.size());
    lists.resize(e.props.size());
    for (std::size_t k = 0; k < e.props.size(); ++k)
    {
      const PlyProperty& p = e.props[k];
      if (p.count_type == Scalar::None)
      {
        if (Spans)
        {
          spans.resize(e.props.size());
          if (Format == PlyFormat::Ascii)
            C.SkipSpace();
          spans[k].first = C.Position();
        }
        values[k] = Value("value", p.type);
        if (Spans)
          spans[k].second = C.Position();
        continue;
      }
      const double n = Value("list length", p.count_type);
      const std::uint64_t min =
        Format == PlyFormat::Ascii ? 2 : static_cast<std::uint64_t>(SizeOf(p.type));
      if (!(n >= 0) || n != std::floor(n))
        C.Fail("bad list length in element '" + e.name + "'");
      if (n > static_cast<double>(C.Left() / min))
        C.Fail("truncated: a list of " + NumberWithDigits(n, 15) + " values in element '" + e.name +
               "' runs past the end of the file");
      auto& l = lists[k];
      l.resize(static_cast<std::size_t>(n));
      for (auto& v : l)
        v = Value("list value", p.type);
    }
  }
  double Scalar(int property) const { return values[static_cast<std::size_t>(property)]; }
  /// With spans kept: where a scalar property's value of the last record
  /// lies in the file, [first, second).
  void KeepSpans() { Spans = true; }
  std::pair<std::size_t, std::size_t> Span(int property) const
  {
    return spans[static_cast<std::size_t>(property)];
  }
  const std::vector<double>& List(int property) const
  {
    return lists[static_cast<std::size_t>(property)];
  }

private:
  double Value(const char* what, parse::Scalar t)
  {
    return Format == PlyFormat::Ascii ? C.Number(what) : C.Binary(t, Little);
  }

  ByteCursor& C;
  PlyFormat Format;
  bool Little;
  std::vector<double> values;
  std::vector<std::vector<double>> lists;
  bool Spans = false;
  std::vector<std::pair<std::size_t, std::size_t>> spans;
};

void ReadPlyVertices(PlyRecords& r, const ByteCursor& c, const PlyLayout& l, MeshData& m)
{
  const std::size_t nv = m.num_points();
  for (std::size_t i = 0; i < nv; ++i)
  {
    r.Read(*l.vertex);
    double* p = &m.xyz[3 * i];
    // float32, as VTK's reader stores them.
    p[0] = static_cast<float>(r.Scalar(l.px));
    p[1] = static_cast<float>(r.Scalar(l.py));
    p[2] = static_cast<float>(r.Scalar(l.pz));
    CheckFinite(c, p, i);
    if (!m.normals.empty())
      for (int k = 0; k < 3; ++k)
        m.normals[3 * i + static_cast<std::size_t>(k)] = static_cast<float>(r.Scalar(l.pn[k]));
    if (!m.uv.empty())
      for (int k = 0; k < 2; ++k)
        m.uv[2 * i + static_cast<std::size_t>(k)] = static_cast<float>(r.Scalar(l.pt[k]));
    const auto cc = static_cast<std::size_t>(m.color_components);
    for (std::size_t k = 0; k < cc; ++k)
      m.colors[cc * i + k] = static_cast<std::uint8_t>(std::clamp(r.Scalar(l.pc[k]), 0.0, 255.0));
  }
}

void ReadPlyFaces(PlyRecords& r,
  const ByteCursor& c,
  const PlyLayout& l,
  const ReadLimits& limits,
  MeshData& m)
{
  const std::size_t nv = m.num_points();
  m.polys.offsets.reserve(static_cast<std::size_t>(l.face->count) + 1);
  for (std::size_t f = 0; f < l.face->count; ++f)
  {
    r.Read(*l.face);
    const auto& list = r.List(l.faceList);
    if (m.polys.conn.size() + list.size() > 3 * limits.MaxFaces())
      c.Fail("more face corners than the limit of " + std::to_string(3 * limits.MaxFaces()));
    for (double v : list)
      m.polys.conn.push_back(CheckedIndex(c, v, nv, "face", f));
    m.polys.offsets.push_back(static_cast<Index>(m.polys.conn.size()));
  }
}
} // namespace

MeshData ParsePly(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  ByteCursor c(bytes, name, "PLY");
  const PlyHeader h = ReadPlyHeader(c, name);
  const PlyLayout l = FindPlyLayout(c, h, limits);
  MeshData m;
  const std::size_t nv = static_cast<std::size_t>(l.vertex->count);
  m.single_precision = true; // VTK's PLY reader keeps float32 points
  m.xyz.resize(3 * nv);
  if (l.HaveNormals())
    m.normals.resize(3 * nv);
  if (l.HaveUv())
    m.uv.resize(2 * nv);
  if (l.HaveColors())
  {
    m.color_components = l.pc[3] >= 0 ? 4 : 3;
    m.colors.resize(static_cast<std::size_t>(m.color_components) * nv);
  }
  PlyRecords records(c, h.format);
  for (const auto& e : h.elements)
  {
    if (&e == l.vertex)
      ReadPlyVertices(records, c, l, m);
    else if (&e == l.face)
      ReadPlyFaces(records, c, l, limits, m);
    else if (!e.props.empty()) // records without properties take no bytes
      for (std::uint64_t i = 0; i < e.count; ++i)
        records.Read(e);
  }
  return m;
}

namespace
{
// A value as the property's type writes it: binary in the file's byte
// order, or ASCII text that reads back to the same value of that type.
std::string EncodePlyValue(double v, parse::Scalar t, PlyFormat f)
{
  char buf[40];
  if (f == PlyFormat::Ascii)
  {
    // As printf's %.9g / %.17g (std::to_chars with a precision writes the
    // same bytes, faster).
    const auto r = t == parse::Scalar::F32
                     ? std::to_chars(buf,
                         buf + sizeof buf,
                         static_cast<double>(static_cast<float>(v)),
                         std::chars_format::general,
                         9)
                     : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
    return std::string(buf, r.ptr);
  }
  std::size_t n = 0;
  if (t == parse::Scalar::F32)
  {
    const float x = static_cast<float>(v);
    std::memcpy(buf, &x, n = sizeof x);
  }
  else
    std::memcpy(buf, &v, n = sizeof v);
  const bool little = f == PlyFormat::Little;
  const std::uint16_t probe = 1;
  const bool hostLittle = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  if (little != hostLittle)
    std::reverse(buf, buf + n);
  return std::string(buf, n);
}
} // namespace

std::string PatchPly(const std::string& bytes,
  const std::string& name,
  const std::vector<double>& xyz,
  const std::vector<double>& normals,
  const ReadLimits& limits)
{
  ByteCursor c(bytes, name, "PLY");
  const PlyHeader h = ReadPlyHeader(c, name);
  const PlyLayout l = FindPlyLayout(c, h, limits);
  const std::size_t nv = static_cast<std::size_t>(l.vertex->count);
  if (xyz.size() != 3 * nv)
    throw std::invalid_argument(name + ": " + std::to_string(xyz.size() / 3) +
                                " points for a PLY file of " + std::to_string(nv) + " vertices");
  const bool patchNormals = l.HaveNormals() && normals.size() == 3 * nv;
  std::vector<int> props = { l.px, l.py, l.pz };
  if (patchNormals)
    props.insert(props.end(), { l.pn[0], l.pn[1], l.pn[2] });
  for (int p : props)
  {
    const parse::Scalar t = l.vertex->props[static_cast<std::size_t>(p)].type;
    if (t != parse::Scalar::F32 && t != parse::Scalar::F64)
      throw std::invalid_argument(name + ": integer vertex coordinates or normals: not patched");
  }
  PlyRecords records(c, h.format);
  records.KeepSpans();
  std::string out;
  out.reserve(bytes.size());
  std::size_t copied = 0;
  for (const auto& e : h.elements)
  {
    if (&e == l.vertex)
      for (std::size_t i = 0; i < nv; ++i)
      {
        records.Read(e);
        for (std::size_t k = 0; k < props.size(); ++k)
        {
          const auto span = records.Span(props[k]);
          const double v = k < 3 ? xyz[3 * i + k] : normals[3 * i + k - 3];
          out.append(bytes, copied, span.first - copied);
          out +=
            EncodePlyValue(v, l.vertex->props[static_cast<std::size_t>(props[k])].type, h.format);
          copied = span.second;
        }
      }
    else if (!e.props.empty())
      for (std::uint64_t i = 0; i < e.count; ++i)
        records.Read(e);
  }
  out.append(bytes, copied, std::string::npos);
  return out;
}
} // namespace meshmark
