// SPDX-License-Identifier: GPL-3.0-or-later
// OBJ: one point per "v" line, faces, lines and points with their
// v/vt/vn indices, materials; and the faithful copy of a file with only its
// v and vn values changed (mesh_readers.h).
#include "formats/mesh_readers.h"

#include "formats/byte_cursor.h"
#include "mesh/vec3.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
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
bool Blank(char c)
{
  return c == ' ' || c == '\t' || c == '\r';
}

// Calls fn(first, end, lineNo) for each line with leading blanks skipped.
template<typename Fn>
void ForEachLine(const std::string& bytes, Fn&& fn)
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
    while (q < le && Blank(*q))
      ++q;
    fn(q, le, lineNo);
    p = le + 1;
  }
}

// The statement of a line ("v", "vt", "f", "usemtl", ...) and where its
// arguments start.
std::string_view Keyword(const char* q, const char* le, const char*& args)
{
  const char* k = q;
  while (k < le && !Blank(*k))
    ++k;
  args = k;
  while (args < le && Blank(*args))
    ++args;
  return std::string_view(q, static_cast<std::size_t>(k - q));
}

// One corner of a face, line or point: 0-based indices, -1 when absent.
struct Corner
{
  std::int64_t v = -1, vt = -1, vn = -1;
};

// The f, l or p elements: element e has corners[offsets[e] .. offsets[e+1]).
struct Elements
{
  std::vector<Corner> corners;
  std::vector<std::size_t> offsets{ 0 };
  std::size_t size() const { return offsets.size() - 1; }
};

// What a scan of the file found: values, and where each v and vn line's
// three numbers are (to replace them and nothing else).
struct ObjScan
{
  std::vector<double> xyz, uv, vn;
  std::vector<std::pair<std::size_t, std::size_t>> v_spans, vn_spans;
  Elements faces, lines, points;
  std::vector<int> face_material; ///< per face: its usemtl's index, -1 before any
  std::vector<std::string> materials;
};

class ObjScanner
{
public:
  ObjScanner(const std::string& bytes, const std::string& name, const ReadLimits& limits)
    : Bytes(bytes)
    , Name(name)
    , Limits(limits)
  {
  }

  ObjScan Run()
  {
    ForEachLine(Bytes, [&](const char* q, const char* le, std::size_t n) { Line(q, le, n); });
    return std::move(S);
  }

private:
  [[noreturn]] void Fail(std::size_t lineNo, const std::string& what) const
  {
    throw InputError(Name + ": line " + std::to_string(lineNo) + ": " + what);
  }

  // n finite numbers (at least `need` of them); returns where they end.
  const char* Numbers(const char* q,
    const char* le,
    int n,
    int need,
    std::vector<double>& out,
    std::size_t lineNo,
    const char* what)
  {
    for (int c = 0; c < n; ++c)
    {
      while (q < le && Blank(*q))
        ++q;
      double v = 0;
      if (q >= le && c >= need)
      {
        out.push_back(0);
        continue;
      }
      const auto r = ScanNumber(q, le, v);
      if (r.ec != std::errc() || !std::isfinite(v))
        Fail(lineNo, std::string(what) + " is not a finite number");
      out.push_back(v);
      q = r.ptr;
    }
    return q;
  }

  std::int64_t ReadIndex(const char*& q, const char* le, std::size_t count, std::size_t lineNo)
  {
    long long idx = 0;
    const auto r = std::from_chars(q, le, idx);
    if (r.ec != std::errc())
      Fail(lineNo, "bad index " + Quote(std::string_view(q, static_cast<std::size_t>(le - q))));
    q = r.ptr;
    // Negative indices count back from the last one defined so far.
    const long long n = static_cast<long long>(count);
    if (idx == 0 || idx > n || idx < -n)
      Fail(lineNo,
        "index " + std::to_string(idx) + " is outside the " + std::to_string(count) +
          " defined before it");
    return idx > 0 ? idx - 1 : n + idx;
  }

  void Element(const char* q, const char* le, std::size_t lineNo, char kind)
  {
    Elements& el = kind == 'f' ? S.faces : kind == 'l' ? S.lines : S.points;
    std::size_t n = 0;
    for (;;)
    {
      while (q < le && Blank(*q))
        ++q;
      if (q >= le || *q == '#')
        break;
      Corner c;
      c.v = ReadIndex(q, le, S.xyz.size() / 3, lineNo);
      if (q < le && *q == '/')
      {
        ++q;
        if (q < le && *q != '/')
          c.vt = ReadIndex(q, le, S.uv.size() / 2, lineNo);
        if (q < le && *q == '/')
        {
          ++q;
          c.vn = ReadIndex(q, le, S.vn.size() / 3, lineNo);
        }
      }
      if (q < le && !Blank(*q))
        Fail(lineNo, "bad corner " + Quote(std::string_view(q, static_cast<std::size_t>(le - q))));
      if (++Corners > 3 * Limits.MaxFaces())
        Fail(lineNo, "more corners than the limit of " + std::to_string(3 * Limits.MaxFaces()));
      el.corners.push_back(c);
      ++n;
    }
    const std::size_t least = kind == 'f' ? 3 : kind == 'l' ? 2 : 1;
    if (n < least)
      Fail(lineNo,
        std::string(kind == 'f'   ? "a face"
                    : kind == 'l' ? "a line"
                                  : "a point element") +
          " needs at least " + std::to_string(least) + " corners");
    el.offsets.push_back(el.corners.size());
    if (kind == 'f')
      S.face_material.push_back(Material);
  }

  void Line(const char* q, const char* le, std::size_t lineNo)
  {
    const char* args = nullptr;
    const std::string_view k = Keyword(q, le, args);
    const auto at = [&](const char* p) { return static_cast<std::size_t>(p - Bytes.data()); };
    if (k == "v")
    {
      if (S.xyz.size() / 3 >= Limits.max_vertices)
        Fail(lineNo, "more vertices than the limit of " + std::to_string(Limits.max_vertices));
      const char* end = Numbers(args, le, 3, 3, S.xyz, lineNo, "a vertex coordinate");
      S.v_spans.emplace_back(at(args), at(end));
    }
    else if (k == "vt")
    {
      if (S.uv.size() / 2 >= 3 * Limits.MaxFaces())
        Fail(lineNo, "more texture coordinates than the limit");
      Numbers(args, le, 2, 1, S.uv, lineNo, "a texture coordinate");
    }
    else if (k == "vn")
    {
      if (S.vn.size() / 3 >= 3 * Limits.MaxFaces())
        Fail(lineNo, "more normals than the limit");
      const char* end = Numbers(args, le, 3, 3, S.vn, lineNo, "a normal's component");
      S.vn_spans.emplace_back(at(args), at(end));
    }
    else if (k == "f" || k == "l" || k == "p")
    {
      if (S.faces.size() + S.lines.size() + S.points.size() >= Limits.MaxFaces())
        Fail(lineNo, "more faces than the limit of " + std::to_string(Limits.MaxFaces()));
      Element(args, le, lineNo, k[0]);
    }
    else if (k == "usemtl")
    {
      const char* e = le;
      while (e > args && Blank(e[-1]))
        --e;
      const std::string m(args, static_cast<std::size_t>(e - args));
      Material = -1;
      for (std::size_t i = 0; i < S.materials.size() && Material < 0; ++i)
        if (S.materials[i] == m)
          Material = static_cast<int>(i);
      if (Material < 0)
      {
        Material = static_cast<int>(S.materials.size());
        S.materials.push_back(m);
      }
    }
  }

  const std::string& Bytes;
  const std::string& Name;
  const ReadLimits& Limits;
  ObjScan S;
  int Material = -1;
  std::uint64_t Corners = 0;
};

// The corners' values of one attribute as one value per point, when every
// corner of a point names the same values (else empty: a seam).
std::vector<float> PerPoint(const ObjScan& s, std::int64_t Corner::*which, int width)
{
  const std::vector<double>& values = width == 2 ? s.uv : s.vn;
  const std::size_t np = s.xyz.size() / 3;
  if (s.faces.corners.empty())
    return {};
  std::vector<std::int64_t> first(np, -1);
  for (const Corner& k : s.faces.corners)
  {
    if (k.*which < 0)
      return {};
    auto& f = first[static_cast<std::size_t>(k.v)];
    if (f < 0)
      f = k.*which;
    else if (f != k.*which)
      for (int d = 0; d < width; ++d)
        if (values[static_cast<std::size_t>(width * f + d)] !=
            values[static_cast<std::size_t>(width * (k.*which) + d)])
          return {};
  }
  std::vector<float> out(width * np, 0.0F);
  for (std::size_t i = 0; i < np; ++i)
    for (int d = 0; first[i] >= 0 && d < width; ++d)
      out[width * i + static_cast<std::size_t>(d)] =
        static_cast<float>(values[static_cast<std::size_t>(width * first[i] + d)]);
  return out;
}
using Vec = Vec3;

// For each normal (vn) the faces use: the sum of the area-weighted normals
// of the faces with a corner that names it (the surface that normal stands
// for: a vertex's smooth normal, or one side of a hard edge), not normalised.
std::vector<Vec> SurfaceOfNormals(const Elements& faces,
  const std::vector<double>& xyz,
  std::size_t nvn)
{
  std::vector<Vec> n(nvn, Vec{ 0, 0, 0 });
  auto p = [&](const Corner& c)
  {
    const double* q = &xyz[3 * static_cast<std::size_t>(c.v)];
    return Vec{ q[0], q[1], q[2] };
  };
  for (std::size_t f = 0; f < faces.size(); ++f)
  {
    const Corner* c = faces.corners.data() + faces.offsets[f];
    const std::size_t k = faces.offsets[f + 1] - faces.offsets[f];
    const Vec o = p(c[0]);
    Vec sum{ 0, 0, 0 };
    for (std::size_t i = 1; i + 1 < k; ++i)
    {
      const Vec a = p(c[i]), b = p(c[i + 1]);
      const Vec t =
        Cross({ a[0] - o[0], a[1] - o[1], a[2] - o[2] }, { b[0] - o[0], b[1] - o[1], b[2] - o[2] });
      for (std::size_t d = 0; d < 3; ++d)
        sum[d] += t[d];
    }
    for (std::size_t i = 0; i < k; ++i)
      if (c[i].vn >= 0)
        for (std::size_t d = 0; d < 3; ++d)
          n[static_cast<std::size_t>(c[i].vn)][d] += sum[d];
  }
  return n;
}

template<typename T>
std::string Triple(const T* v)
{
  std::string out;
  char buf[32];
  for (int c = 0; c < 3; ++c)
  {
    const auto r = std::to_chars(buf, buf + sizeof buf, v[c]);
    if (c)
      out += ' ';
    out.append(buf, r.ptr);
  }
  return out;
}
} // namespace

MeshData ParseObj(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  ObjScan s = ObjScanner(bytes, name, limits).Run();
  MeshData m;
  auto cells = [](const Elements& el, CellList& out)
  {
    out.offsets.assign(el.offsets.begin(), el.offsets.end());
    out.conn.reserve(el.corners.size());
    for (const Corner& c : el.corners)
      out.conn.push_back(static_cast<Index>(c.v));
  };
  cells(s.faces, m.polys);
  cells(s.lines, m.lines);
  cells(s.points, m.verts);
  m.uv = PerPoint(s, &Corner::vt, 2);
  m.normals = PerPoint(s, &Corner::vn, 3);
  if (!s.materials.empty())
  {
    m.material_names = std::move(s.materials);
    m.material_ids = std::move(s.face_material);
  }
  m.xyz = std::move(s.xyz);
  return m;
}

std::string PatchObj(const std::string& bytes,
  const std::string& name,
  const std::vector<double>& xyz,
  const ReadLimits& limits)
{
  const ObjScan s = ObjScanner(bytes, name, limits).Run();
  const std::size_t nv = s.xyz.size() / 3;
  if (xyz.size() != 3 * nv)
    throw std::invalid_argument(name + ": " + std::to_string(xyz.size() / 3) +
                                " points for an OBJ file of " + std::to_string(nv) + " vertices");
  // Each normal turns with the faces that use it.
  const std::size_t nvn = s.vn.size() / 3;
  const std::vector<Vec> before = SurfaceOfNormals(s.faces, s.xyz, nvn);
  const std::vector<Vec> after = SurfaceOfNormals(s.faces, xyz, nvn);
  // Replacements in file order: v and vn lines interleave.
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, std::string>> edits;
  for (std::size_t i = 0; i < nv; ++i)
    if (std::memcmp(&xyz[3 * i], &s.xyz[3 * i], 3 * sizeof(double)) != 0)
      edits.push_back({ s.v_spans[i], Triple(&xyz[3 * i]) });
  for (std::size_t j = 0; j < nvn; ++j)
  {
    const Vec v{ s.vn[3 * j], s.vn[3 * j + 1], s.vn[3 * j + 2] };
    const Vec r = TurnedWith(v, before[j], after[j]);
    const std::array<float, 3> f{
      static_cast<float>(r[0]), static_cast<float>(r[1]), static_cast<float>(r[2])
    };
    const std::array<float, 3> was{
      static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])
    };
    if (f != was)
      edits.push_back({ s.vn_spans[j], Triple(f.data()) });
  }
  std::sort(edits.begin(),
    edits.end(),
    [](const auto& a, const auto& b) { return a.first.first < b.first.first; });
  std::string out;
  out.reserve(bytes.size() + bytes.size() / 4);
  std::size_t copied = 0;
  for (const auto& e : edits)
  {
    out.append(bytes, copied, e.first.first - copied);
    out += e.second;
    copied = e.first.second;
  }
  out.append(bytes, copied, std::string::npos);
  return out;
}

std::vector<std::string> ObjMaterialLibraries(const std::string& bytes)
{
  std::vector<std::string> out;
  ForEachLine(bytes,
    [&](const char* q, const char* le, std::size_t)
    {
      const char* args = nullptr;
      if (Keyword(q, le, args) != "mtllib")
        return;
      // Names are separated by blanks (a name with a space cannot be told
      // from two names; such a library is not found, and not copied).
      while (args < le)
      {
        const char* e = args;
        while (e < le && !Blank(*e))
          ++e;
        if (e > args)
          out.emplace_back(args, static_cast<std::size_t>(e - args));
        args = e;
        while (args < le && Blank(*args))
          ++args;
      }
    });
  return out;
}

std::vector<std::string> MtlTextureFiles(const std::string& bytes)
{
  std::vector<std::string> out;
  ForEachLine(bytes,
    [&](const char* q, const char* le, std::size_t)
    {
      const char* args = nullptr;
      const std::string_view k = Keyword(q, le, args);
      if (k.rfind("map_", 0) != 0 && k != "bump" && k != "disp" && k != "decal" && k != "refl" &&
          k != "norm")
        return;
      // Options come first ("-bm 0.5", "-s 1 1 1", "-clamp on", "-imfchan r");
      // the file name is the rest of the line (it may hold spaces).
      auto word = [&](const char*& p)
      {
        while (p < le && Blank(*p))
          ++p;
        const char* b = p;
        while (p < le && !Blank(*p))
          ++p;
        return std::string_view(b, static_cast<std::size_t>(p - b));
      };
      const char* p = args;
      for (;;)
      {
        const char* mark = p;
        const std::string_view w = word(p);
        if (w.empty())
          return;
        if (w[0] != '-')
        {
          p = mark;
          break;
        }
        if (w == "-imfchan" || w == "-type")
        {
          word(p);
          continue;
        }
        for (;;)
        {
          const char* before = p;
          const std::string_view a = word(p);
          double v = 0;
          const bool number =
            !a.empty() && ScanNumber(a.data(), a.data() + a.size(), v).ptr == a.data() + a.size();
          if (!(number || a == "on" || a == "off"))
          {
            p = before;
            break;
          }
        }
      }
      while (p < le && Blank(*p))
        ++p;
      const char* e = le;
      while (e > p && Blank(e[-1]))
        --e;
      if (e > p)
        out.emplace_back(p, static_cast<std::size_t>(e - p));
    });
  return out;
}
} // namespace meshmark
