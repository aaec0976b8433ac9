// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/mesh_formats.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <zlib.h>

namespace meshmark
{
std::string ReadFileBytes(const std::string& path, std::uint64_t max_bytes)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  }
  std::string out;
  // A regular file's size, reserved at once (no doubling of the buffer).
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0 && static_cast<std::uint64_t>(size) <= max_bytes)
    out.reserve(static_cast<std::size_t>(size));
  in.clear();
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0)
  {
    out.append(buf, static_cast<std::size_t>(in.gcount()));
    if (out.size() > max_bytes)
      throw InputError(path + ": longer than " + std::to_string(max_bytes) +
                       " bytes (a device or pipe that does not end?)");
  }
  if (in.bad())
  {
    throw InputError(path + ": read error");
  }
  return out;
}

std::string Gunzip(const std::string& compressed, const std::string& name, std::uint64_t max_bytes)
{
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) // 15 + 32: accept gzip and zlib headers
  {
    throw InputError(name + ": zlib initialisation failed");
  }
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(compressed.data()));
  zs.avail_in = static_cast<uInt>(compressed.size());
  std::string out;
  char buf[1 << 16];
  int ret;
  do
  {
    zs.next_out = reinterpret_cast<Bytef*>(buf);
    zs.avail_out = sizeof(buf);
    ret = inflate(&zs, Z_NO_FLUSH);
    if (ret != Z_OK && ret != Z_STREAM_END)
    {
      inflateEnd(&zs);
      throw InputError(name + ": corrupt or truncated gzip data");
    }
    out.append(buf, sizeof(buf) - zs.avail_out);
    if (out.size() > max_bytes)
    {
      inflateEnd(&zs);
      throw InputError(name + ": expands to more than " + std::to_string(max_bytes >> 20) +
                       " MiB, the cap on gzip input (--max-gz-size)");
    }
  } while (ret != Z_STREAM_END && (zs.avail_in > 0 || zs.avail_out == 0));
  inflateEnd(&zs);
  if (ret != Z_STREAM_END)
  {
    throw InputError(name + ": truncated gzip data");
  }
  return out;
}

namespace
{
// Minimal tokenizer over a text buffer that skips whitespace and '#' comments.
class Tokens
{
public:
  Tokens(const std::string& text, const std::string& name)
    : P(text.data())
    , End(text.data() + text.size())
    , Name(name)
  {
  }
  bool Next(std::string_view& tok)
  {
    for (;;)
    {
      while (P < End && std::isspace(static_cast<unsigned char>(*P)))
        ++P;
      if (P < End && *P == '#')
      {
        while (P < End && *P != '\n')
          ++P;
        continue;
      }
      break;
    }
    if (P >= End)
      return false;
    const char* s = P;
    while (P < End && !std::isspace(static_cast<unsigned char>(*P)) && *P != '#')
      ++P;
    tok = std::string_view(s, static_cast<std::size_t>(P - s));
    return true;
  }
  std::string_view Need(const char* what)
  {
    std::string_view t;
    if (!Next(t))
      throw InputError(Name + ": truncated OFF file (expected " + what + ")");
    return t;
  }
  template<typename T>
  T Number(const char* what)
  {
    const std::string_view t = Need(what);
    T v{};
    auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      throw InputError(Name + ": bad " + what + " '" + std::string(t) + "' in OFF file");
    return v;
  }
  std::size_t Left() const { return static_cast<std::size_t>(End - P); }
  // Skip the rest of the current line (colour values after a face).
  void SkipLine()
  {
    while (P < End && *P != '\n')
      ++P;
  }

private:
  const char* P;
  const char* End;
  const std::string& Name;
};
} // namespace

PolygonMesh ParseOff(const std::string& text, const std::string& name, const ReadLimits& limits)
{
  Tokens tok(text, name);
  std::string_view head;
  if (!tok.Next(head))
    throw InputError(name + ": empty file");
  std::string h(head);
  std::size_t nv, nf;
  if (h.size() >= 3 && h.compare(h.size() - 3, 3, "OFF") == 0)
  {
    nv = tok.Number<std::size_t>("vertex count");
  }
  else
  {
    // Header keyword is optional in some writers: the first token is the count.
    std::size_t v = 0;
    auto r = std::from_chars(h.data(), h.data() + h.size(), v);
    if (r.ec != std::errc() || r.ptr != h.data() + h.size())
      throw InputError(name + ": not an OFF file (starts with '" + h.substr(0, 20) + "')");
    nv = v;
  }
  nf = tok.Number<std::size_t>("face count");
  tok.Number<std::size_t>("edge count");
  const bool has_normals = h.find('N') != std::string::npos && h != "OFF";
  // Counts against the limits and the bytes left (a number takes at least
  // two: a digit and a separator) before anything is allocated.
  if (nv > limits.max_vertices)
    throw InputError(name + ": " + std::to_string(nv) + " vertices is over the limit of " +
                     std::to_string(limits.max_vertices) + " (--max-vertices)");
  if (nf > limits.MaxFaces())
    throw InputError(name + ": " + std::to_string(nf) + " faces is over the limit of " +
                     std::to_string(limits.MaxFaces()));
  if (6 * nv + 4 * nf > tok.Left() + 1)
    throw InputError(name + ": truncated OFF file (the header declares " + std::to_string(nv) +
                     " vertices and " + std::to_string(nf) + " faces, more than the " +
                     std::to_string(tok.Left()) + " bytes after it hold)");
  PolygonMesh m;
  m.xyz.resize(3 * nv);
  for (std::size_t i = 0; i < nv; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      m.xyz[3 * i + c] = tok.Number<double>("vertex coordinate");
      if (!std::isfinite(m.xyz[3 * i + c]))
        throw InputError(
          name + ": vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or Inf)");
    }
    if (has_normals)
      for (int c = 0; c < 3; ++c)
        tok.Number<double>("vertex normal");
    if (h.find('C') != std::string::npos)
      tok.SkipLine();
  }
  m.offsets.reserve(nf + 1);
  m.conn.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
  {
    const auto n = tok.Number<std::size_t>("face size");
    if (n > tok.Left() / 2 + 1)
      throw InputError(name + ": truncated OFF file (face " + std::to_string(f) + " declares " +
                       std::to_string(n) + " vertices)");
    for (std::size_t k = 0; k < n; ++k)
    {
      const auto idx = tok.Number<Index>("vertex index");
      if (idx < 0 || static_cast<std::size_t>(idx) >= nv)
        throw InputError(name + ": face " + std::to_string(f) + " uses vertex " +
                         std::to_string(idx) + ", but there are only " + std::to_string(nv));
      m.conn.push_back(idx);
    }
    m.offsets.push_back(static_cast<Index>(m.conn.size()));
    tok.SkipLine(); // optional face colour
  }
  return m;
}

std::string FormatOff(const PolygonMesh& mesh)
{
  std::string out =
    "OFF\n" + std::to_string(mesh.num_vertices()) + " " + std::to_string(mesh.num_faces()) + " 0\n";
  char buf[128];
  for (std::size_t i = 0; i < mesh.num_vertices(); ++i)
  {
    // %.17g round-trips doubles exactly.
    std::snprintf(buf,
      sizeof(buf),
      "%.17g %.17g %.17g\n",
      mesh.xyz[3 * i],
      mesh.xyz[3 * i + 1],
      mesh.xyz[3 * i + 2]);
    out += buf;
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
  {
    out += std::to_string(mesh.offsets[f + 1] - mesh.offsets[f]);
    for (Index k = mesh.offsets[f]; k < mesh.offsets[f + 1]; ++k)
    {
      out += ' ';
      out += std::to_string(mesh.conn[static_cast<std::size_t>(k)]);
    }
    out += '\n';
  }
  return out;
}

namespace
{
void AppendLE(std::string& out, const void* p, std::size_t n)
{
  // Every platform MeshMark builds for is little-endian.
  out.append(static_cast<const char*>(p), n);
}
} // namespace

std::string FormatPly(const PolygonMesh& mesh, const PointAttributes& a)
{
  const std::size_t nv = mesh.num_vertices();
  const bool normals = a.normals.size() == 3 * nv && nv > 0;
  const bool uv = a.uv.size() == 2 * nv && nv > 0;
  const int cc = a.color_components;
  const bool colors = (cc == 3 || cc == 4) && a.colors.size() == static_cast<std::size_t>(cc) * nv;
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment VTK generated PLY File\n"
                    "obj_info vtkPolyData points and polygons: vtk4.0\nelement vertex " +
                    std::to_string(nv) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals)
    out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (uv)
    out += "property float u\nproperty float v\n";
  if (colors)
    out += std::string("property uchar red\nproperty uchar green\nproperty uchar blue\n") +
           (cc == 4 ? "property uchar alpha\n" : "");
  out += "element face " + std::to_string(mesh.num_faces()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + 12 * nv + 13 * mesh.num_faces());
  for (std::size_t i = 0; i < nv; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      const float f = static_cast<float>(mesh.xyz[3 * i + static_cast<std::size_t>(c)]);
      AppendLE(out, &f, 4);
    }
    if (normals)
      for (int c = 0; c < 3; ++c)
        AppendLE(out, &a.normals[3 * i + static_cast<std::size_t>(c)], 4);
    if (uv)
      for (int c = 0; c < 2; ++c)
        AppendLE(out, &a.uv[2 * i + static_cast<std::size_t>(c)], 4);
    if (colors)
      for (int c = 0; c < cc; ++c)
        out.push_back(static_cast<char>(
          a.colors[static_cast<std::size_t>(cc) * i + static_cast<std::size_t>(c)]));
  }
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
  {
    const Index n = mesh.offsets[f + 1] - mesh.offsets[f];
    if (n > 255)
      throw std::invalid_argument("PLY: a face of more than 255 vertices");
    out.push_back(static_cast<char>(n));
    for (Index k = mesh.offsets[f]; k < mesh.offsets[f + 1]; ++k)
    {
      const auto id = static_cast<std::int32_t>(mesh.conn[static_cast<std::size_t>(k)]);
      AppendLE(out, &id, 4);
    }
  }
  return out;
}

std::string FormatObj(const PolygonMesh& mesh, const PointAttributes& a)
{
  const std::size_t nv = mesh.num_vertices();
  const bool normals = a.normals.size() == 3 * nv && nv > 0;
  const bool uv = a.uv.size() == 2 * nv && nv > 0;
  std::string out = "# Generated by Visualization Toolkit\n";
  char buf[32];
  auto put = [&](const char* tag, const auto* values, int n)
  {
    out += tag;
    for (int c = 0; c < n; ++c)
    {
      auto r = std::to_chars(buf, buf + sizeof buf, values[c]);
      out += ' ';
      out.append(buf, r.ptr);
    }
    out += '\n';
  };
  for (std::size_t i = 0; i < nv; ++i)
    put("v", &mesh.xyz[3 * i], 3);
  if (uv)
    for (std::size_t i = 0; i < nv; ++i)
      put("vt", &a.uv[2 * i], 2);
  if (normals)
    for (std::size_t i = 0; i < nv; ++i)
      put("vn", &a.normals[3 * i], 3);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
  {
    out += 'f';
    for (Index k = mesh.offsets[f]; k < mesh.offsets[f + 1]; ++k)
    {
      const std::string id = std::to_string(mesh.conn[static_cast<std::size_t>(k)] + 1);
      out += ' ' + id;
      if (uv && normals)
        out += '/' + id + '/' + id;
      else if (uv)
        out += '/' + id;
      else if (normals)
        out += "//" + id;
    }
    out += '\n';
  }
  return out;
}

std::string FormatStl(const PolygonMesh& mesh)
{
  std::string out = "Visualization Toolkit generated SLA File";
  out.resize(80, '\0');
  std::uint32_t count = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    count +=
      static_cast<std::uint32_t>(std::max<Index>(0, mesh.offsets[f + 1] - mesh.offsets[f] - 2));
  AppendLE(out, &count, 4);
  auto point = [&](Index v, float* p)
  {
    for (int c = 0; c < 3; ++c)
      p[c] =
        static_cast<float>(mesh.xyz[3 * static_cast<std::size_t>(v) + static_cast<std::size_t>(c)]);
  };
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    for (Index k = mesh.offsets[f] + 1; k + 1 < mesh.offsets[f + 1]; ++k)
    {
      float p[3][3];
      point(mesh.conn[static_cast<std::size_t>(mesh.offsets[f])], p[0]);
      point(mesh.conn[static_cast<std::size_t>(k)], p[1]);
      point(mesh.conn[static_cast<std::size_t>(k + 1)], p[2]);
      double u[3], w[3], n[3];
      for (int c = 0; c < 3; ++c)
      {
        u[c] = double(p[1][c]) - p[0][c];
        w[c] = double(p[2][c]) - p[0][c];
      }
      n[0] = u[1] * w[2] - u[2] * w[1];
      n[1] = u[2] * w[0] - u[0] * w[2];
      n[2] = u[0] * w[1] - u[1] * w[0];
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      float nf[3];
      for (int c = 0; c < 3; ++c)
        nf[c] = len > 0 ? static_cast<float>(n[c] / len) : 0.0f;
      AppendLE(out, nf, 12);
      AppendLE(out, p, 36);
      out.append(2, '\0');
    }
  return out;
}

namespace
{
// Parses the nested JSON number array that follows `key` (e.g. "positions").
std::vector<std::vector<double>> JsArrayAfter(const std::string& text,
  const std::string& key,
  const std::string& name)
{
  const std::size_t at = text.find(key);
  if (at == std::string::npos)
    throw InputError(name + ": no '" + key + "' array in JavaScript mesh module");
  std::size_t p = text.find('[', at);
  if (p == std::string::npos)
    throw InputError(name + ": '" + key + "' is not followed by an array");
  ++p; // outer '['
  std::vector<std::vector<double>> rows;
  const char* s = text.data();
  const std::size_t n = text.size();
  for (;;)
  {
    while (p < n && (std::isspace(static_cast<unsigned char>(s[p])) || s[p] == ','))
      ++p;
    if (p >= n)
      throw InputError(name + ": truncated '" + key + "' array");
    if (s[p] == ']')
      break;
    if (s[p] != '[')
      throw InputError(name + ": unexpected character in '" + key + "' array");
    ++p;
    std::vector<double> row;
    for (;;)
    {
      while (p < n && (std::isspace(static_cast<unsigned char>(s[p])) || s[p] == ','))
        ++p;
      if (p >= n)
        throw InputError(name + ": truncated '" + key + "' array");
      if (s[p] == ']')
      {
        ++p;
        break;
      }
      double v;
      auto r = std::from_chars(s + p, s + n, v);
      if (r.ec != std::errc())
        throw InputError(name + ": bad number in '" + key + "' array");
      row.push_back(v);
      p = static_cast<std::size_t>(r.ptr - s);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}
} // namespace

PolygonMesh ParseJsMesh(const std::string& text, const std::string& name, const ReadLimits& limits)
{
  const auto pos = JsArrayAfter(text, "positions", name);
  if (pos.size() > limits.max_vertices)
    throw InputError(name + ": " + std::to_string(pos.size()) + " vertices is over the limit of " +
                     std::to_string(limits.max_vertices) + " (--max-vertices)");
  const auto cells = JsArrayAfter(text, "cells", name);
  PolygonMesh m;
  m.xyz.reserve(3 * pos.size());
  for (const auto& p : pos)
  {
    if (p.size() != 3)
      throw InputError(name + ": a position does not have 3 coordinates");
    m.xyz.insert(m.xyz.end(), p.begin(), p.end());
  }
  for (const auto& c : cells)
  {
    for (double v : c)
    {
      if (v < 0 || v >= static_cast<double>(pos.size()) || v != static_cast<double>(Index(v)))
        throw InputError(name + ": cell index " + std::to_string(v) + " out of range");
      m.conn.push_back(static_cast<Index>(v));
    }
    m.offsets.push_back(static_cast<Index>(m.conn.size()));
  }
  return m;
}
} // namespace meshmark
