// SPDX-License-Identifier: GPL-3.0-or-later
// Legacy VTK polydata, ASCII and binary (mesh_readers.h).
#include "formats/mesh_readers.h"

#include "formats/byte_cursor.h"
#include "formats/text.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace meshmark
{
using namespace parse;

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

  ByteCursor C;
  const ReadLimits& Limits;
  bool BinaryMode = false;
};
} // namespace

MeshData ParseLegacyVtk(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  return LegacyParser(bytes, name, limits).Parse();
}
} // namespace meshmark
