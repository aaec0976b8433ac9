// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_formats.h"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <zlib.h>

namespace meshmark
{
std::string ReadFileBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad())
  {
    throw InputError(path + ": read error");
  }
  return ss.str();
}

void WriteFileAtomically(const std::string& path, const std::string& bytes)
{
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::string tmp = dir + "." + base + ".tmp" + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out)
    {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place (" + why + ")");
  }
}

std::string Gunzip(const std::string& compressed, const std::string& name)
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

PolygonMesh ParseOff(const std::string& text, const std::string& name)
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
  PolygonMesh m;
  m.xyz.resize(3 * nv);
  for (std::size_t i = 0; i < nv; ++i)
  {
    for (int c = 0; c < 3; ++c)
      m.xyz[3 * i + c] = tok.Number<double>("vertex coordinate");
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

PolygonMesh ParseJsMesh(const std::string& text, const std::string& name)
{
  const auto pos = JsArrayAfter(text, "positions", name);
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
