// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 (.gltf and .glb): loading, accessors, the default scene
// flattened into one surface (gltf.h, gltf_detail.h).
#include "formats/gltf.h"

#include "formats/companions.h"
#include "formats/draco_detail.h"
#include "formats/file_policy.h"
#include "formats/gltf_detail.h"
#include "formats/mesh_formats.h"
#include "formats/text.h"
#include "mesh/vec3.h"

#include <cmath>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace meshmark
{
namespace gltf_detail
{
namespace
{
constexpr std::uint32_t kGlbMagic = 0x46546C67, kJsonChunk = 0x4E4F534A, kBinChunk = 0x004E4942;

std::uint32_t U32(const std::string& b, std::size_t at)
{
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k)
    v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(k)]);
  return v;
}

[[noreturn]] void Fail(const std::string& name, const std::string& what)
{
  throw InputError(name + ": " + what);
}

// A string from the file, for a message: quoted, at most 60 characters.
std::string Quoted(const std::string& s)
{
  return JsonText(nlohmann::json(s.size() > 60 ? s.substr(0, 60) + "..." : s));
}

// A non-negative integer member (def when absent); fails otherwise.
std::uint64_t Count(const Asset& a,
  const ojson& o,
  const char* key,
  std::uint64_t def,
  const std::string& what)
{
  if (!o.is_object() || !o.contains(key))
    return def;
  const ojson& v = o[key];
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
    Fail(a.name, what + ": \"" + key + "\" is not a non-negative integer");
  return v.get<std::uint64_t>();
}

// The element of an array member at a JSON index, checked.
const ojson& Item(const Asset& a, const char* array, const ojson& index, const std::string& what)
{
  if (!index.is_number_integer() || index.get<std::int64_t>() < 0 || !a.doc.contains(array) ||
      !a.doc[array].is_array() || index.get<std::uint64_t>() >= a.doc[array].size())
    Fail(a.name, what + ": no " + array + " " + (index.is_number() ? index.dump() : "index"));
  const ojson& item = a.doc[array][index.get<std::size_t>()];
  if (!item.is_object())
    Fail(a.name, what + ": " + array + " " + index.dump() + " is not an object");
  return item;
}

} // namespace

std::string PercentDecoded(const std::string& s)
{
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    const auto hex = [](char c)
    {
      return c >= '0' && c <= '9'   ? c - '0'
             : c >= 'a' && c <= 'f' ? c - 'a' + 10
             : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                    : -1;
    };
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0)
    {
      out += static_cast<char>(16 * hex(s[i + 1]) + hex(s[i + 2]));
      i += 2;
    }
    else
      out += s[i];
  }
  return out;
}

namespace
{
std::string DataUriBytes(const Asset& a, const std::string& uri, std::size_t b)
{
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos || uri.compare(comma >= 7 ? comma - 7 : 0, 7, ";base64") != 0)
    Fail(a.name, "buffer " + std::to_string(b) + ": a data: URI that is not base64");
  std::string bytes;
  if (!Base64Decode(uri.substr(comma + 1), bytes))
    Fail(a.name, "buffer " + std::to_string(b) + ": its data: URI is not valid base64");
  return bytes;
}

void LoadBuffers(Asset& a, const std::string& glbBin, bool haveBin, const ReadLimits& limits)
{
  if (!a.doc.contains("buffers"))
    return;
  if (!a.doc["buffers"].is_array())
    Fail(a.name, "\"buffers\" is not an array");
  for (std::size_t b = 0; b < a.doc["buffers"].size(); ++b)
  {
    const ojson& j = a.doc["buffers"][b];
    const std::string what = "buffer " + std::to_string(b);
    if (!j.is_object())
      Fail(a.name, what + " is not an object");
    const std::uint64_t length = Count(a, j, "byteLength", 0, what);
    if (length > limits.max_expanded_bytes)
      Fail(a.name, what + ": byteLength " + std::to_string(length) + " is over the limit");
    Buffer buf;
    if (!j.contains("uri"))
    {
      if (!a.glb || b != 0 || !haveBin)
        Fail(a.name, what + " has no uri (only a GLB's first buffer may, with a BIN chunk)");
      buf.source = Source::GlbChunk;
      buf.bytes = glbBin;
    }
    else
    {
      if (!j["uri"].is_string())
        Fail(a.name, what + ": its uri is not a string");
      const std::string uri = j["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0)
      {
        buf.source = Source::DataUri;
        buf.uri = uri;
        buf.bytes = DataUriBytes(a, uri, b);
      }
      else
      {
        buf.source = Source::File;
        buf.uri = PercentDecoded(uri);
        const std::string rel = CompanionRelativeName(buf.uri);
        if (rel.empty())
          Fail(a.name,
            what + ": uri " + Quoted(uri) + " is not a relative name inside the asset's folder");
        const std::string path = a.folder + "/" + rel;
        CheckInputFile(path, a.folder, "the buffer " + rel);
        buf.bytes = ReadFileBytes(path, limits.max_expanded_bytes);
      }
    }
    if (buf.bytes.size() < length)
      Fail(a.name,
        what + ": " + std::to_string(buf.bytes.size()) + " bytes where byteLength says " +
          std::to_string(length));
    buf.bytes.resize(length); // a GLB chunk is padded to 4 bytes
    a.buffers.push_back(std::move(buf));
  }
}
} // namespace

Asset Load(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  Asset a;
  a.name = name;
  a.folder = ParentFolder(name);
  std::string json, bin;
  bool haveBin = false;
  if (bytes.size() >= 4 && U32(bytes, 0) == kGlbMagic)
  {
    a.glb = true;
    if (bytes.size() < 20)
      Fail(name, "truncated GLB header");
    if (U32(bytes, 4) != 2)
      Fail(name, "GLB version " + std::to_string(U32(bytes, 4)) + " (only 2 is glTF 2.0)");
    const std::uint64_t total = U32(bytes, 8);
    if (total > bytes.size())
      Fail(name,
        "the GLB header says " + std::to_string(total) + " bytes, the file has " +
          std::to_string(bytes.size()));
    std::uint64_t at = 12;
    for (int chunk = 0; at < total; ++chunk)
    {
      if (at + 8 > total)
        Fail(name, "truncated GLB chunk header");
      const std::uint64_t len = U32(bytes, at), type = U32(bytes, at + 4);
      if (len > total - at - 8)
        Fail(name, "GLB chunk " + std::to_string(chunk) + " runs past the end of the file");
      std::string data = bytes.substr(at + 8, len);
      if (chunk == 0 && type != kJsonChunk)
        Fail(name, "the first GLB chunk is not JSON");
      if (chunk == 0)
        json = std::move(data);
      else if (chunk == 1 && type == kBinChunk)
      {
        bin = std::move(data);
        haveBin = true;
      }
      else
        a.other_chunks.emplace_back(static_cast<std::uint32_t>(type), std::move(data));
      at += 8 + len;
    }
    if (json.empty())
      Fail(name, "no JSON chunk");
  }
  else
    json = bytes;
  if (JsonNestingDepth(json) > kMaxJsonDepth)
    Fail(name, "the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  a.doc = ojson::parse(json, nullptr, false);
  if (a.doc.is_discarded() || !a.doc.is_object())
    Fail(name,
      a.glb ? "the GLB's JSON chunk is not a JSON object" : "not a glTF file (not a JSON object)");
  if (!a.doc.contains("asset") || !a.doc["asset"].is_object() ||
      !a.doc["asset"].contains("version") || !a.doc["asset"]["version"].is_string() ||
      a.doc["asset"]["version"].get<std::string>().rfind("2.", 0) != 0)
    Fail(name, "not glTF 2.0 (asset.version must be \"2.x\")");
  LoadBuffers(a, bin, haveBin, limits);
  return a;
}

Accessor View(const Asset& a, const ojson& index, const char* type, const char* role)
{
  const std::string what =
    std::string(role) + " accessor " + (index.is_number() ? index.dump() : "?");
  const ojson& j = Item(a, "accessors", index, role);
  Accessor acc;
  acc.index = index.get<int>();
  acc.count = Count(a, j, "count", 0, what);
  if (acc.count > 3 * ReadLimits().MaxFaces() * 4)
    Fail(a.name, what + ": count " + std::to_string(acc.count) + " is over the limit");
  if (!j.contains("componentType") || !j["componentType"].is_number_integer())
    Fail(a.name, what + ": no componentType");
  acc.component_type = j["componentType"].get<int>();
  switch (acc.component_type)
  {
    case 5120:
    case 5121:
      acc.component_size = 1;
      break;
    case 5122:
    case 5123:
      acc.component_size = 2;
      break;
    case 5125:
    case 5126:
      acc.component_size = 4;
      break;
    default:
      Fail(a.name,
        what + ": componentType " + std::to_string(acc.component_type) + " is not one of glTF's");
  }
  const std::string t =
    j.contains("type") && j["type"].is_string() ? j["type"].get<std::string>() : "";
  acc.components = t == "SCALAR" ? 1 : t == "VEC2" ? 2 : t == "VEC3" ? 3 : t == "VEC4" ? 4 : 0;
  if (acc.components == 0 || (type[0] && t != type))
    Fail(a.name,
      what + ": type " + Quoted(t) + (type[0] ? std::string(" where ") + type + " is needed" : ""));
  acc.normalized =
    j.contains("normalized") && j["normalized"].is_boolean() && j["normalized"].get<bool>();
  if (j.contains("sparse"))
    Fail(a.name, what + ": sparse accessors are not read");
  const std::uint64_t elem = static_cast<std::uint64_t>(acc.components * acc.component_size);
  if (!j.contains("bufferView"))
    return acc; // zeros
  const ojson& v = Item(a, "bufferViews", j["bufferView"], what);
  const std::uint64_t buffer = v.contains("buffer") && v["buffer"].is_number_unsigned()
                                 ? v["buffer"].get<std::uint64_t>()
                                 : ~std::uint64_t(0);
  if (buffer >= a.buffers.size())
    Fail(a.name, what + ": its bufferView names no buffer");
  const std::uint64_t viewOffset = Count(a, v, "byteOffset", 0, what),
                      viewLength = Count(a, v, "byteLength", 0, what);
  const std::uint64_t size = a.buffers[buffer].bytes.size();
  if (viewOffset > size || viewLength > size - viewOffset)
    Fail(a.name, what + ": its bufferView runs past its buffer");
  acc.stride = Count(a, v, "byteStride", 0, what);
  if (acc.stride == 0)
    acc.stride = elem;
  if (acc.stride < elem || acc.stride > 252)
    Fail(a.name,
      what + ": byteStride " + std::to_string(acc.stride) + " for elements of " +
        std::to_string(elem) + " bytes");
  const std::uint64_t offset = Count(a, j, "byteOffset", 0, what);
  if (offset % static_cast<std::uint64_t>(acc.component_size) != 0)
    Fail(a.name, what + ": byteOffset not a multiple of the component size");
  if (acc.count > 0 &&
      (offset > viewLength || (acc.count - 1) > (viewLength - offset) / acc.stride ||
        offset + (acc.count - 1) * acc.stride + elem > viewLength))
    Fail(a.name, what + ": " + std::to_string(acc.count) + " elements run past its bufferView");
  acc.buffer = static_cast<int>(buffer);
  acc.offset = viewOffset + offset;
  return acc;
}

double Get(const Asset& a, const Accessor& acc, std::uint64_t i, int c)
{
  if (acc.buffer < 0)
    return 0;
  const char* p = a.buffers[static_cast<std::size_t>(acc.buffer)].bytes.data() + acc.offset +
                  i * acc.stride + static_cast<std::uint64_t>(c * acc.component_size);
  switch (acc.component_type)
  {
    case 5126:
    {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case 5120:
    {
      const auto v = static_cast<std::int8_t>(*p);
      return acc.normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case 5121:
    {
      const auto v = static_cast<std::uint8_t>(*p);
      return acc.normalized ? v / 255.0 : v;
    }
    case 5122:
    {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return acc.normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case 5123:
    {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return acc.normalized ? v / 65535.0 : v;
    }
    default:
    {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

std::uint64_t GetIndex(const Asset& a, const Accessor& acc, std::uint64_t i)
{
  if (acc.buffer < 0)
    return 0;
  const char* p =
    a.buffers[static_cast<std::size_t>(acc.buffer)].bytes.data() + acc.offset + i * acc.stride;
  if (acc.component_size == 1)
    return static_cast<std::uint8_t>(*p);
  if (acc.component_size == 2)
  {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

bool InverseLinear(const Mat4& m, std::array<double, 9>& inv)
{
  // Column-major 4x4: the linear part's (row r, column c) is m[4c + r].
  std::array<double, 9> l;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      l[static_cast<std::size_t>(3 * r + c)] = m[static_cast<std::size_t>(4 * c + r)];
  return Inverse3x3(l, inv);
}

std::pair<const char*, std::size_t> DracoBytes(const Asset& a,
  const ojson& ext,
  const std::string& what)
{
  if (!ext.is_object() || !ext.contains("bufferView") || !ext.contains("attributes") ||
      !ext["attributes"].is_object() || !ext["attributes"].contains("POSITION") ||
      !ext["attributes"]["POSITION"].is_number_unsigned())
    Fail(
      a.name, what + ": KHR_draco_mesh_compression without a bufferView and a POSITION attribute");
  const ojson& v = Item(a, "bufferViews", ext["bufferView"], what);
  const std::uint64_t buffer = v.contains("buffer") && v["buffer"].is_number_unsigned()
                                 ? v["buffer"].get<std::uint64_t>()
                                 : ~std::uint64_t(0);
  if (buffer >= a.buffers.size())
    Fail(a.name, what + ": its Draco bufferView names no buffer");
  const std::uint64_t off = Count(a, v, "byteOffset", 0, what),
                      len = Count(a, v, "byteLength", 0, what);
  const std::string& b = a.buffers[buffer].bytes;
  if (off > b.size() || len > b.size() - off)
    Fail(a.name, what + ": its Draco bufferView runs past its buffer");
  return { b.data() + off, static_cast<std::size_t>(len) };
}

namespace
{
Mat4 Multiply(const Mat4& a, const Mat4& b)
{
  Mat4 m{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
    {
      double s = 0;
      for (int k = 0; k < 4; ++k)
        s += a[static_cast<std::size_t>(4 * k + r)] * b[static_cast<std::size_t>(4 * c + k)];
      m[static_cast<std::size_t>(4 * c + r)] = s;
    }
  return m;
}

std::vector<double> Numbers(const Asset& a,
  const ojson& node,
  const char* key,
  std::size_t n,
  const std::string& what)
{
  std::vector<double> v;
  if (!node.contains(key))
    return v;
  const ojson& j = node[key];
  if (!j.is_array() || j.size() != n)
    Fail(a.name, what + ": \"" + key + "\" is not " + std::to_string(n) + " numbers");
  for (const auto& x : j)
  {
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      Fail(a.name, what + ": \"" + key + "\" holds a value that is not a finite number");
    v.push_back(x.get<double>());
  }
  return v;
}

Mat4 LocalMatrix(const Asset& a, const ojson& node, const std::string& what)
{
  Mat4 m{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  const std::vector<double> mat = Numbers(a, node, "matrix", 16, what);
  if (!mat.empty())
  {
    std::copy(mat.begin(), mat.end(), m.begin());
    return m;
  }
  const std::vector<double> t = Numbers(a, node, "translation", 3, what),
                            r = Numbers(a, node, "rotation", 4, what),
                            s = Numbers(a, node, "scale", 3, what);
  // M = T * R * S.
  double x = 0, y = 0, z = 0, w = 1;
  if (!r.empty())
  {
    const double l = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    if (!(l > 0))
      Fail(a.name, what + ": a zero rotation quaternion");
    x = r[0] / l, y = r[1] / l, z = r[2] / l, w = r[3] / l;
  }
  const double R[9] = { 1 - 2 * (y * y + z * z),
    2 * (x * y - z * w),
    2 * (x * z + y * w),
    2 * (x * y + z * w),
    1 - 2 * (x * x + z * z),
    2 * (y * z - x * w),
    2 * (x * z - y * w),
    2 * (y * z + x * w),
    1 - 2 * (x * x + y * y) };
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row)
      m[static_cast<std::size_t>(4 * c + row)] =
        R[3 * row + c] * (s.empty() ? 1 : s[static_cast<std::size_t>(c)]);
  for (int row = 0; row < 3; ++row)
    m[static_cast<std::size_t>(12 + row)] = t.empty() ? 0 : t[static_cast<std::size_t>(row)];
  return m;
}

// The roots of the default scene: its nodes, or without scenes every node
// that is no other's child.
std::vector<std::uint64_t> Roots(const Asset& a)
{
  std::vector<std::uint64_t> roots;
  const std::size_t nodes =
    a.doc.contains("nodes") && a.doc["nodes"].is_array() ? a.doc["nodes"].size() : 0;
  if (a.doc.contains("scenes") && a.doc["scenes"].is_array() && !a.doc["scenes"].empty())
  {
    const ojson s = a.doc.contains("scene") ? a.doc["scene"] : ojson(0);
    const ojson& scene = Item(a, "scenes", s, "the default scene");
    if (scene.contains("nodes"))
    {
      if (!scene["nodes"].is_array())
        Fail(a.name, "the default scene's \"nodes\" is not an array");
      for (const auto& n : scene["nodes"])
      {
        if (!n.is_number_unsigned() || n.get<std::uint64_t>() >= nodes)
          Fail(a.name, "the default scene names a node that does not exist");
        roots.push_back(n.get<std::uint64_t>());
      }
    }
    return roots;
  }
  std::vector<char> child(nodes, 0);
  for (std::size_t n = 0; n < nodes; ++n)
    if (a.doc["nodes"][n].is_object() && a.doc["nodes"][n].contains("children") &&
        a.doc["nodes"][n]["children"].is_array())
      for (const auto& c : a.doc["nodes"][n]["children"])
        if (c.is_number_unsigned() && c.get<std::uint64_t>() < nodes)
          child[c.get<std::size_t>()] = 1;
  for (std::size_t n = 0; n < nodes; ++n)
    if (!child[n])
      roots.push_back(n);
  return roots;
}

// A Draco-compressed primitive's points (float, 3 per point) and triangles.
void DecodeDraco(const Asset& a,
  const ojson& ext,
  std::vector<double>& xyz,
  std::vector<std::uint64_t>& tri,
  const ReadLimits& limits,
  const std::string& what)
{
  const std::pair<const char*, std::size_t> bytes = DracoBytes(a, ext, what);
  const DracoMesh m = DecodeDracoMesh(bytes.first,
    bytes.second,
    static_cast<int>(ext["attributes"]["POSITION"].get<std::uint32_t>()),
    a.name + ": " + what,
    limits);
  xyz = m.xyz;
  tri = m.tri;
}

class Flattener
{
public:
  Flattener(const Asset& a, const ReadLimits& limits)
    : A(a)
    , Limits(limits)
  {
  }

  Scene Run()
  {
    const std::size_t nodes =
      A.doc.contains("nodes") && A.doc["nodes"].is_array() ? A.doc["nodes"].size() : 0;
    Reached.assign(nodes, 0);
    const Mat4 id{ 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    // Depth first, in order, without recursion: (node, parent's world).
    std::vector<std::pair<std::uint64_t, Mat4>> stack;
    const std::vector<std::uint64_t> roots = Roots(A);
    for (auto r = roots.rbegin(); r != roots.rend(); ++r)
      stack.emplace_back(*r, id);
    while (!stack.empty())
    {
      const auto [n, parent] = stack.back();
      stack.pop_back();
      const std::string what = "node " + std::to_string(n);
      if (Reached[n]++)
        Fail(A.name, what + " is reached twice (a cycle, or a node with two parents)");
      const ojson& node = A.doc["nodes"][n];
      if (!node.is_object())
        Fail(A.name, what + " is not an object");
      const Mat4 world = Multiply(parent, LocalMatrix(A, node, what));
      if (node.contains("mesh"))
        Mesh(static_cast<int>(n), node["mesh"], world);
      if (node.contains("children"))
      {
        if (!node["children"].is_array())
          Fail(A.name, what + ": \"children\" is not an array");
        for (auto c = node["children"].rbegin(); c != node["children"].rend(); ++c)
        {
          if (!c->is_number_unsigned() || c->get<std::uint64_t>() >= nodes)
            Fail(A.name, what + " names a child that does not exist");
          stack.emplace_back(c->get<std::uint64_t>(), world);
        }
      }
    }
    S.mesh.polys.offsets.reserve(S.mesh.polys.conn.size() / 3 + 1);
    for (std::size_t t = 0; t < S.mesh.polys.conn.size() / 3; ++t)
      S.mesh.polys.offsets.push_back(static_cast<Index>(3 * (t + 1)));
    return std::move(S);
  }

private:
  void Mesh(int node, const ojson& meshIndex, const Mat4& world)
  {
    const ojson& mesh = Item(A, "meshes", meshIndex, "node " + std::to_string(node));
    if (!mesh.contains("primitives") || !mesh["primitives"].is_array())
      Fail(A.name, "mesh " + meshIndex.dump() + " has no primitives");
    std::map<int, std::uint64_t> blocks; // POSITION accessor -> first point, in this node
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p)
    {
      const ojson& prim = mesh["primitives"][p];
      const std::string what = "mesh " + meshIndex.dump() + " primitive " + std::to_string(p);
      const std::uint64_t mode = prim.is_object() ? Count(A, prim, "mode", 4, what) : 99;
      if (mode < 4 || mode > 6 || !prim.contains("attributes") || !prim["attributes"].is_object() ||
          !prim["attributes"].contains("POSITION"))
        continue; // points, lines, or nothing to mark
      Instance in;
      in.node = node;
      in.mesh = meshIndex.get<int>();
      in.primitive = static_cast<int>(p);
      in.world = world;
      std::vector<double> local;
      std::vector<std::uint64_t> corners;
      const bool draco = prim.contains("extensions") && prim["extensions"].is_object() &&
                         prim["extensions"].contains("KHR_draco_mesh_compression");
      if (draco)
        DecodeDraco(
          A, prim["extensions"]["KHR_draco_mesh_compression"], local, corners, Limits, what);
      else
      {
        const Accessor pos = View(A, prim["attributes"]["POSITION"], "VEC3", "POSITION");
        in.position = pos.index;
        auto found = blocks.find(pos.index);
        if (found != blocks.end())
        {
          in.first = found->second;
          in.shares_points = true;
        }
        else
        {
          if (pos.count > Limits.max_vertices)
            Fail(A.name,
              what + ": more vertices than the limit of " + std::to_string(Limits.max_vertices));
          local.resize(3 * pos.count);
          for (std::uint64_t i = 0; i < pos.count; ++i)
            for (int c = 0; c < 3; ++c)
              local[3 * i + static_cast<std::size_t>(c)] = Get(A, pos, i, c);
        }
        in.count = pos.count;
        std::vector<std::uint64_t> idx;
        if (prim.contains("indices"))
        {
          const Accessor ia = View(A, prim["indices"], "SCALAR", "indices");
          if (ia.component_type != 5121 && ia.component_type != 5123 && ia.component_type != 5125)
            Fail(A.name, what + ": indices are not unsigned integers");
          if (ia.count > 3 * Limits.MaxFaces())
            Fail(A.name,
              what + ": more indices than the limit of " + std::to_string(3 * Limits.MaxFaces()));
          idx.resize(ia.count);
          for (std::uint64_t i = 0; i < ia.count; ++i)
            idx[i] = GetIndex(A, ia, i);
        }
        else
          for (std::uint64_t i = 0; i < pos.count; ++i)
            idx.push_back(i);
        corners = Triangles(idx, mode);
      }
      if (draco)
        in.count = local.size() / 3;
      if (!in.shares_points)
      {
        in.first = S.mesh.xyz.size() / 3;
        if (in.first + in.count > Limits.max_vertices)
          Fail(A.name, "more vertices than the limit of " + std::to_string(Limits.max_vertices));
        for (std::uint64_t i = 0; i < in.count; ++i)
          for (int r = 0; r < 3; ++r)
          {
            const double* q = &local[3 * i];
            S.mesh.xyz.push_back(world[static_cast<std::size_t>(r)] * q[0] +
                                 world[static_cast<std::size_t>(4 + r)] * q[1] +
                                 world[static_cast<std::size_t>(8 + r)] * q[2] +
                                 world[static_cast<std::size_t>(12 + r)]);
          }
        if (!draco)
          blocks[in.position] = in.first;
      }
      if (S.mesh.polys.conn.size() + corners.size() > 3 * Limits.MaxFaces())
        Fail(A.name, "more faces than the limit of " + std::to_string(Limits.MaxFaces()));
      in.corner_begin = S.mesh.polys.conn.size();
      for (std::uint64_t c : corners)
      {
        if (c >= in.count)
          Fail(A.name,
            what + ": index " + std::to_string(c) + " is outside its " + std::to_string(in.count) +
              " vertices");
        S.mesh.polys.conn.push_back(static_cast<Index>(in.first + c));
      }
      in.corner_end = S.mesh.polys.conn.size();
      in.draco = draco;
      S.instances.push_back(in);
    }
  }

  // Triangles (3 indices each) of a triangle list, strip or fan.
  static std::vector<std::uint64_t> Triangles(const std::vector<std::uint64_t>& idx,
    std::uint64_t mode)
  {
    std::vector<std::uint64_t> t;
    if (mode == 4)
      t.assign(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(idx.size() / 3 * 3));
    else
      for (std::size_t i = 2; i < idx.size(); ++i)
      {
        if (mode == 6)
          t.insert(t.end(), { idx[0], idx[i - 1], idx[i] });
        else if (i % 2 == 0)
          t.insert(t.end(), { idx[i - 2], idx[i - 1], idx[i] });
        else
          t.insert(t.end(), { idx[i - 1], idx[i - 2], idx[i] });
      }
    return t;
  }

  const Asset& A;
  const ReadLimits& Limits;
  std::vector<int> Reached;
  Scene S;
};
} // namespace

Scene Flatten(const Asset& a, const ReadLimits& limits)
{
  return Flattener(a, limits).Run();
}
} // namespace gltf_detail

MeshData ParseGltf(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  using namespace gltf_detail;
  const Asset a = Load(bytes, name, limits);
  MeshData m = Flatten(a, limits).mesh;
  if (m.xyz.empty())
    throw InputError(name + ": no triangle primitive in the default scene");
  return m;
}
} // namespace meshmark
