// SPDX-License-Identifier: GPL-3.0-or-later
// The VTK XML pre-pass before VTK's XML reader (mesh_readers.h).
#include "formats/mesh_readers.h"

#include "formats/byte_cursor.h"
#include "formats/text.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace meshmark
{
using namespace parse;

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
