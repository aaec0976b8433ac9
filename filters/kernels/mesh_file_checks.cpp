// SPDX-License-Identifier: GPL-3.0-or-later
#include "mesh_file_checks.h"

#include "mesh_types.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

namespace meshmark
{
namespace
{
struct PlyProperty
{
  bool list = false;
  int count_size = 0; // bytes of the list count
  int size = 0;       // bytes of a value
  bool count_signed = false;
};

struct PlyElement
{
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
};

int TypeSize(const std::string& t, bool* is_signed = nullptr)
{
  struct T
  {
    const char* n;
    int s;
    bool sg;
  };
  static const T types[] = { { "char", 1, true },
    { "uchar", 1, false },
    { "short", 2, true },
    { "ushort", 2, false },
    { "int", 4, true },
    { "uint", 4, false },
    { "float", 4, true },
    { "double", 8, true },
    { "int8", 1, true },
    { "uint8", 1, false },
    { "int16", 2, true },
    { "uint16", 2, false },
    { "int32", 4, true },
    { "uint32", 4, false },
    { "float32", 4, true },
    { "float64", 8, true } };
  for (const auto& x : types)
    if (t == x.n)
    {
      if (is_signed)
        *is_signed = x.sg;
      return x.s;
    }
  return 0;
}

std::uint64_t ReadCount(const unsigned char* p, int size, bool little)
{
  std::uint64_t v = 0;
  for (int i = 0; i < size; ++i)
  {
    const int b = little ? size - 1 - i : i;
    v = (v << 8) | p[b];
  }
  return v;
}
} // namespace

void CheckPlyComplete(const std::string& bytes, const std::string& name)
{
  const std::size_t end = bytes.find("end_header");
  if (bytes.compare(0, 3, "ply") != 0 || end == std::string::npos)
    throw InputError(name + ": not a PLY file (no 'ply' magic or no 'end_header')");
  std::istringstream header(bytes.substr(0, end));
  std::string line, format;
  std::vector<PlyElement> elements;
  while (std::getline(header, line))
  {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format")
      ls >> format;
    else if (word == "element")
    {
      PlyElement e;
      ls >> e.name >> e.count;
      if (!ls)
        throw InputError(name + ": bad PLY element line '" + line + "'");
      elements.push_back(e);
    }
    else if (word == "property")
    {
      if (elements.empty())
        throw InputError(name + ": PLY property before any element");
      std::string type;
      ls >> type;
      PlyProperty p;
      if (type == "list")
      {
        std::string ct, it;
        ls >> ct >> it;
        p.list = true;
        p.count_size = TypeSize(ct, &p.count_signed);
        p.size = TypeSize(it);
        if (!p.count_size || !p.size)
          throw InputError(name + ": unknown PLY type in '" + line + "'");
      }
      else
      {
        p.size = TypeSize(type);
        if (!p.size)
          throw InputError(name + ": unknown PLY type '" + type + "'");
      }
      elements.back().props.push_back(p);
    }
  }
  std::size_t pos = bytes.find('\n', end);
  if (pos == std::string::npos)
    throw InputError(name + ": PLY file ends after its header");
  ++pos;
  const std::string truncated = name + ": truncated PLY file (the header declares more data)";
  if (format == "ascii")
  {
    const char* p = bytes.data() + pos;
    const char* e = bytes.data() + bytes.size();
    auto next = [&](double& v)
    {
      while (p < e && std::isspace(static_cast<unsigned char>(*p)))
        ++p;
      if (p >= e)
        throw InputError(truncated);
      auto r = std::from_chars(p, e, v);
      if (r.ec != std::errc())
        throw InputError(name + ": bad number in PLY data");
      p = r.ptr;
    };
    double v;
    for (const auto& el : elements)
      for (std::uint64_t i = 0; i < el.count; ++i)
        for (const auto& pr : el.props)
        {
          next(v);
          if (pr.list)
          {
            if (v < 0 || v != std::floor(v))
              throw InputError(name + ": bad list length in PLY data");
            for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(v); ++k)
            {
              double x;
              next(x);
            }
          }
        }
    return;
  }
  bool little;
  if (format == "binary_little_endian")
    little = true;
  else if (format == "binary_big_endian")
    little = false;
  else
    throw InputError(name + ": unknown PLY format '" + format + "'");
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t size = bytes.size();
  for (const auto& el : elements)
  {
    // Fixed-size elements are checked in one step.
    bool fixed = true;
    std::uint64_t stride = 0;
    for (const auto& pr : el.props)
    {
      fixed = fixed && !pr.list;
      stride += static_cast<std::uint64_t>(pr.size);
    }
    if (fixed)
    {
      if (stride && el.count > (size - pos) / stride)
        throw InputError(truncated);
      pos += static_cast<std::size_t>(el.count * stride);
      continue;
    }
    for (std::uint64_t i = 0; i < el.count; ++i)
      for (const auto& pr : el.props)
      {
        if (!pr.list)
        {
          if (pos + static_cast<std::size_t>(pr.size) > size)
            throw InputError(truncated);
          pos += static_cast<std::size_t>(pr.size);
          continue;
        }
        if (pos + static_cast<std::size_t>(pr.count_size) > size)
          throw InputError(truncated);
        std::uint64_t n = ReadCount(data + pos, pr.count_size, little);
        if (pr.count_signed && (n >> (8 * pr.count_size - 1)) & 1u)
          throw InputError(name + ": negative list length in PLY data");
        pos += static_cast<std::size_t>(pr.count_size);
        if (n > (size - pos) / static_cast<std::uint64_t>(pr.size))
          throw InputError(truncated);
        pos += static_cast<std::size_t>(n * static_cast<std::uint64_t>(pr.size));
      }
  }
}

void CheckObjVertices(const std::string& bytes, const std::string& name)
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
    if (le - p > 2 && p[0] == 'v' && (p[1] == ' ' || p[1] == '\t'))
    {
      const char* q = p + 2;
      for (int c = 0; c < 3; ++c)
      {
        while (q < le && (*q == ' ' || *q == '\t'))
          ++q;
        double v;
        auto r = std::from_chars(q, le, v);
        if (r.ec != std::errc() || !std::isfinite(v))
          throw InputError(name + ": line " + std::to_string(lineNo) +
                           ": vertex coordinate is not a finite number");
        q = r.ptr;
      }
    }
    p = le + 1;
  }
}
} // namespace meshmark
