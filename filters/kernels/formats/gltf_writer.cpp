// SPDX-License-Identifier: GPL-3.0-or-later
// glTF 2.0 copies: the asset with its positions moved and its normals
// turned, everything else kept; and new assets of a mesh (gltf.h).
#include "formats/gltf.h"

#include "formats/companions.h"
#include "formats/draco_detail.h"
#include "formats/gltf_detail.h"
#include "formats/text.h"
#include "mesh/vec3.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace meshmark
{
using namespace gltf_detail;

namespace
{
using Vec = Vec3;

// Component c of element i stored as v, in the accessor's type (integers
// rounded and clamped; normalized ones scaled as the specification says).
void Set(Asset& a, const Accessor& acc, std::uint64_t i, int c, double v)
{
  char* p = a.buffers[static_cast<std::size_t>(acc.buffer)].bytes.data() + acc.offset +
            i * acc.stride + static_cast<std::uint64_t>(c * acc.component_size);
  auto integer = [&](double lo, double hi, double scale)
  { return std::min(hi, std::max(lo, std::round(acc.normalized ? v * scale : v))); };
  switch (acc.component_type)
  {
    case 5126:
    {
      const float f = static_cast<float>(v);
      std::memcpy(p, &f, 4);
      break;
    }
    case 5120:
      *p = static_cast<char>(static_cast<std::int8_t>(integer(-127, 127, 127)));
      break;
    case 5121:
      *p = static_cast<char>(static_cast<std::uint8_t>(integer(0, 255, 255)));
      break;
    case 5122:
    {
      const auto s = static_cast<std::int16_t>(integer(-32767, 32767, 32767));
      std::memcpy(p, &s, 2);
      break;
    }
    case 5123:
    {
      const auto s = static_cast<std::uint16_t>(integer(0, 65535, 65535));
      std::memcpy(p, &s, 2);
      break;
    }
    default:
    {
      const auto s = static_cast<std::uint32_t>(integer(0, 4294967295.0, 4294967295.0));
      std::memcpy(p, &s, 4);
    }
  }
}

// The stored value as JSON's min/max hold it: the component type's own
// values (integers as integers).
ojson Stored(const Asset& a, const Accessor& acc, std::uint64_t i, int c)
{
  Accessor raw = acc;
  raw.normalized = false;
  const double v = Get(a, raw, i, c);
  if (acc.component_type == 5126)
    return ojson(v);
  return ojson(static_cast<std::int64_t>(v));
}

// The accessor's min and max recomputed from its stored values (when it
// has them, or always: a POSITION accessor must).
void Bounds(Asset& a, const Accessor& acc, bool always)
{
  ojson& j = a.doc["accessors"][static_cast<std::size_t>(acc.index)];
  if (acc.count == 0 || (!always && !j.contains("min") && !j.contains("max")))
    return;
  Accessor raw = acc;
  raw.normalized = false;
  ojson lo = ojson::array(), hi = ojson::array();
  for (int c = 0; c < acc.components; ++c)
  {
    std::uint64_t imin = 0, imax = 0;
    for (std::uint64_t i = 1; i < acc.count; ++i)
    {
      const double v = Get(a, raw, i, c);
      if (v < Get(a, raw, imin, c))
        imin = i;
      if (v > Get(a, raw, imax, c))
        imax = i;
    }
    lo.push_back(Stored(a, acc, imin, c));
    hi.push_back(Stored(a, acc, imax, c));
  }
  if (always || j.contains("min"))
    j["min"] = lo;
  if (always || j.contains("max"))
    j["max"] = hi;
}

// Area-weighted vertex normals of triangles (local indices) over points.
std::vector<Vec> VertexNormals(const std::vector<std::uint64_t>& tri,
  const std::vector<double>& p,
  std::size_t n)
{
  std::vector<Vec> out(n, Vec{ 0, 0, 0 });
  for (std::size_t t = 0; t + 2 < tri.size(); t += 3)
  {
    const double* a = &p[3 * tri[t]];
    const double* b = &p[3 * tri[t + 1]];
    const double* c = &p[3 * tri[t + 2]];
    const Vec f =
      Cross({ b[0] - a[0], b[1] - a[1], b[2] - a[2] }, { c[0] - a[0], c[1] - a[1], c[2] - a[2] });
    for (int k = 0; k < 3; ++k)
      for (std::size_t d = 0; d < 3; ++d)
        out[tri[t + static_cast<std::size_t>(k)]][d] += f[d];
  }
  return out;
}

// What one POSITION accessor gets: the mean displacement of its elements
// in the mesh's frame, and the triangles and primitives of its first node.
struct Target
{
  Accessor view;
  std::vector<double> sum;
  std::vector<int> uses;
  int first_node = -1;
  std::vector<std::uint64_t> tri;
  std::vector<std::pair<int, int>> primitives; // (mesh, primitive)
};

// The targets of a scene flattened after Decompress (no Draco primitive
// left), each with the mean displacement xyz asks for (none without xyz).
std::map<int, Target> Targets(const Asset& a, const Scene& s, const std::vector<double>* xyz)
{
  std::map<int, Target> targets;
  for (const Instance& in : s.instances)
  {
    Target& t = targets[in.position];
    if (t.first_node < 0)
    {
      t.view = View(a, ojson(in.position), "VEC3", "POSITION");
      if (t.view.buffer < 0)
        throw std::invalid_argument(
          a.name + ": a POSITION accessor without a bufferView is not written back");
      t.sum.assign(3 * t.view.count, 0.0);
      t.uses.assign(t.view.count, 0);
      t.first_node = in.node;
    }
    if (in.node == t.first_node)
    {
      for (std::size_t k = in.corner_begin; k < in.corner_end; ++k)
        t.tri.push_back(static_cast<std::uint64_t>(s.mesh.polys.conn[k]) - in.first);
      t.primitives.emplace_back(in.mesh, in.primitive);
    }
    std::array<double, 9> inv;
    if (!xyz || in.shares_points || !InverseLinear(in.world, inv))
      continue;
    for (std::uint64_t i = 0; i < in.count; ++i)
    {
      const std::size_t g = 3 * static_cast<std::size_t>(in.first + i);
      const double d[3] = { (*xyz)[g] - s.mesh.xyz[g],
        (*xyz)[g + 1] - s.mesh.xyz[g + 1],
        (*xyz)[g + 2] - s.mesh.xyz[g + 2] };
      for (std::size_t r = 0; r < 3; ++r)
        t.sum[3 * i + r] += inv[3 * r] * d[0] + inv[3 * r + 1] * d[1] + inv[3 * r + 2] * d[2];
      ++t.uses[i];
    }
  }
  return targets;
}

// The buffers a copy rewrites: those holding the targets' positions and
// their primitives' normals and tangents.
std::set<int> RewrittenBuffers(const Asset& a, const std::map<int, Target>& targets)
{
  std::set<int> out;
  for (const auto& [index, t] : targets)
  {
    out.insert(t.view.buffer);
    for (const auto& [mesh, prim] : t.primitives)
    {
      const ojson& attrs = a.doc["meshes"][static_cast<std::size_t>(mesh)]["primitives"]
                                [static_cast<std::size_t>(prim)]["attributes"];
      for (const char* key : { "NORMAL", "TANGENT" })
        if (attrs.contains(key))
        {
          const Accessor n = View(a, attrs[key], "", key);
          if (n.buffer >= 0)
            out.insert(n.buffer);
        }
    }
  }
  return out;
}

// The normals (and tangents) of the target's primitives turned from the
// surface before to the surface after.
void TurnNormals(Asset& a,
  const Target& t,
  const std::vector<double>& before,
  const std::vector<double>& after,
  std::set<int>& done)
{
  const std::vector<Vec> nb = VertexNormals(t.tri, before, t.view.count),
                         na = VertexNormals(t.tri, after, t.view.count);
  for (const auto& [mesh, prim] : t.primitives)
  {
    const ojson attrs = a.doc["meshes"][static_cast<std::size_t>(mesh)]["primitives"]
                             [static_cast<std::size_t>(prim)]["attributes"];
    for (const char* key : { "NORMAL", "TANGENT" })
    {
      if (!attrs.contains(key))
        continue;
      const Accessor n = View(a, attrs[key], key[0] == 'N' ? "VEC3" : "VEC4", key);
      if (n.buffer < 0 || n.count != t.view.count || !done.insert(n.index).second)
        continue;
      if (n.component_type != 5126 &&
          !((n.component_type == 5120 || n.component_type == 5122) && n.normalized))
        continue;
      for (std::uint64_t i = 0; i < n.count; ++i)
      {
        const Vec v{ Get(a, n, i, 0), Get(a, n, i, 1), Get(a, n, i, 2) };
        const Vec r = TurnedWith(v, nb[i], na[i]);
        if (r != v)
          for (int c = 0; c < 3; ++c)
            Set(a, n, i, c, r[static_cast<std::size_t>(c)]);
      }
      Bounds(a, n, false);
    }
  }
}

void Pad(std::string& s, char with)
{
  while (s.size() % 4)
    s += with;
}

void PutU32(std::string& out, std::uint64_t v)
{
  for (int k = 0; k < 4; ++k)
    out += static_cast<char>((v >> (8 * k)) & 0xFF);
}

std::string Glb(const std::string& json,
  const std::string* bin,
  const std::vector<std::pair<std::uint32_t, std::string>>& other)
{
  std::string j = json, b = bin ? *bin : std::string();
  Pad(j, ' ');
  Pad(b, '\0');
  std::string out = "glTF";
  std::uint64_t total = 12 + 8 + j.size() + (bin ? 8 + b.size() : 0);
  for (const auto& c : other)
    total += 8 + c.second.size();
  PutU32(out, 2);
  PutU32(out, total);
  PutU32(out, j.size());
  PutU32(out, 0x4E4F534A);
  out += j;
  if (bin)
  {
    PutU32(out, b.size());
    PutU32(out, 0x004E4942);
    out += b;
  }
  for (const auto& c : other)
  {
    PutU32(out, c.second.size());
    PutU32(out, c.first);
    out += c.second;
  }
  return out;
}

std::string PercentEncoded(const std::string& s)
{
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s)
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/')
      out += static_cast<char>(c);
    else
    {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  return out;
}

std::string Dump(const ojson& doc, int indent)
{
  return doc.dump(indent, ' ', false, ojson::error_handler_t::replace);
}
// Appends bytes to buffer b (4-byte aligned) as a new bufferView; its index.
int AppendView(Asset& a, std::size_t b, const std::string& bytes, int target)
{
  Buffer& buf = a.buffers[b];
  while (buf.bytes.size() % 4)
    buf.bytes += '\0';
  ojson view = {
    { "buffer", b }, { "byteOffset", buf.bytes.size() }, { "byteLength", bytes.size() }
  };
  if (target)
    view["target"] = target;
  buf.bytes += bytes;
  a.doc["buffers"][b]["byteLength"] = buf.bytes.size();
  if (!a.doc.contains("bufferViews") || !a.doc["bufferViews"].is_array())
    a.doc["bufferViews"] = ojson::array();
  a.doc["bufferViews"].push_back(view);
  return static_cast<int>(a.doc["bufferViews"].size() - 1);
}

// Accessor `index` given a new bufferView of count elements in buffer b,
// filled by value(i, c); its min/max recomputed where it has them (always
// for POSITION).
template<class Fn>
void Refill(Asset& a,
  const ojson& index,
  std::size_t b,
  std::uint64_t count,
  int target,
  const char* role,
  Fn&& value)
{
  ojson& acc = a.doc["accessors"][index.get<std::size_t>()];
  Accessor shape = View(a, index, "", role); // its type, before it has data
  const std::uint64_t elem = static_cast<std::uint64_t>(shape.components * shape.component_size);
  acc["bufferView"] = AppendView(a, b, std::string(count * elem, '\0'), target);
  acc.erase("byteOffset");
  acc["count"] = count;
  const Accessor filled = View(a, index, "", role);
  for (std::uint64_t i = 0; i < count; ++i)
    for (int c = 0; c < filled.components; ++c)
      Set(a, filled, i, c, value(i, c));
  Bounds(a, filled, std::string(role) == "POSITION");
}

// Every Draco-compressed primitive decoded into plain accessors (its
// attributes and indices in a new bufferView each, in the GLB's chunk or
// in a new buffer), the extension taken off it, and off the asset when no
// primitive uses it any more. The points keep Draco's order, so the
// surface read is the same before and after.
void Decompress(Asset& a, const ReadLimits& limits)
{
  const char* kExt = "KHR_draco_mesh_compression";
  if (!a.doc.contains("meshes") || !a.doc["meshes"].is_array())
    return;
  std::size_t target = ~std::size_t(0);
  bool left = false;
  for (std::size_t m = 0; m < a.doc["meshes"].size(); ++m)
  {
    ojson& mesh = a.doc["meshes"][m];
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
      continue;
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p)
    {
      ojson& prim = mesh["primitives"][p];
      if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object() ||
          !prim["extensions"].contains(kExt) || !prim.contains("attributes") ||
          !prim["attributes"].is_object())
        continue;
      const std::string what =
        a.name + ": mesh " + std::to_string(m) + " primitive " + std::to_string(p);
      const ojson ext = prim["extensions"][kExt];
      const auto bytes = DracoBytes(a, ext, what);
      const std::unique_ptr<draco::Mesh> d = DecodeDraco(bytes.first, bytes.second, what, limits);
      if (target == ~std::size_t(0))
      {
        if (a.glb && !a.buffers.empty() && a.buffers[0].source == Source::GlbChunk)
          target = 0;
        else
        {
          a.buffers.push_back({ Source::File, "", "" });
          if (!a.doc.contains("buffers") || !a.doc["buffers"].is_array())
            a.doc["buffers"] = ojson::array();
          a.doc["buffers"].push_back({ { "byteLength", 0 } });
          target = a.buffers.size() - 1;
        }
      }
      for (const auto& [name, id] : ext["attributes"].items())
      {
        if (!prim["attributes"].contains(name) || !id.is_number_unsigned())
          continue;
        const draco::PointAttribute* att = d->GetAttributeByUniqueId(id.get<std::uint32_t>());
        if (!att || att->num_components() < 1 || att->num_components() > 4)
          throw InputError(
            what + ": the Draco data has no attribute " + id.dump() + " for " + name);
        std::vector<float> values(4 * d->num_points(), 0.0F);
        for (std::uint32_t i = 0; i < d->num_points(); ++i)
          att->ConvertValue<float>(
            att->mapped_index(draco::PointIndex(i)), att->num_components(), &values[4 * i]);
        Refill(a,
          prim["attributes"][name],
          target,
          d->num_points(),
          34962,
          name.c_str(),
          [&](std::uint64_t i, int c)
          { return static_cast<double>(values[4 * i + static_cast<std::size_t>(c)]); });
      }
      if (!prim.contains("indices"))
      {
        a.doc["accessors"].push_back(
          { { "componentType", 5125 }, { "count", 0 }, { "type", "SCALAR" } });
        prim["indices"] = a.doc["accessors"].size() - 1;
      }
      Refill(a,
        prim["indices"],
        target,
        3 * static_cast<std::uint64_t>(d->num_faces()),
        34963,
        "indices",
        [&](std::uint64_t i, int)
        {
          return static_cast<double>(
            d->face(draco::FaceIndex(static_cast<std::uint32_t>(i / 3)))[i % 3].value());
        });
      prim["extensions"].erase(kExt);
      if (prim["extensions"].empty())
        prim.erase("extensions");
    }
    for (const auto& prim : mesh["primitives"])
      left = left || (prim.is_object() && prim.contains("extensions") &&
                       prim["extensions"].is_object() && prim["extensions"].contains(kExt));
  }
  if (target == ~std::size_t(0) || left)
    return;
  for (const char* list : { "extensionsUsed", "extensionsRequired" })
    if (a.doc.contains(list) && a.doc[list].is_array())
    {
      ojson kept = ojson::array();
      for (const auto& e : a.doc[list])
        if (e != kExt)
          kept.push_back(e);
      if (kept.empty())
        a.doc.erase(list);
      else
        a.doc[list] = kept;
    }
}
} // namespace

std::vector<GltfOutput> PatchGltf(const std::string& bytes,
  const std::string& name,
  const std::string& copy,
  const std::vector<double>& xyz,
  const ReadLimits& limits)
{
  Asset a = Load(bytes, name, limits);
  Decompress(a, limits);
  const Scene s = Flatten(a, limits);
  if (xyz.size() != s.mesh.xyz.size())
    throw std::invalid_argument(name + ": " + std::to_string(xyz.size() / 3) +
                                " points for a glTF surface of " +
                                std::to_string(s.mesh.xyz.size() / 3));
  const std::map<int, Target> targets = Targets(a, s, &xyz);
  const std::set<int> rewritten = RewrittenBuffers(a, targets);
  std::set<int> normalsDone;
  for (const auto& [index, t] : targets)
  {
    std::vector<double> before(3 * t.view.count), after(3 * t.view.count);
    for (std::uint64_t i = 0; i < t.view.count; ++i)
      for (int c = 0; c < 3; ++c)
      {
        const std::size_t k = 3 * i + static_cast<std::size_t>(c);
        before[k] = Get(a, t.view, i, c);
        if (t.uses[i] > 0 && t.sum[k] != 0)
          Set(a, t.view, i, c, before[k] + t.sum[k] / t.uses[i]);
        after[k] = Get(a, t.view, i, c);
      }
    Bounds(a, t.view, true);
    TurnNormals(a, t, before, after, normalsDone);
  }
  // The buffers rewritten: in the GLB's chunk, in their data: URI, or in a
  // file named after the copy.
  const auto slash = copy.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : copy.substr(0, slash + 1);
  std::string stem = copy.substr(slash == std::string::npos ? 0 : slash + 1);
  stem = stem.substr(0, stem.find_last_of('.'));
  std::size_t files = 0;
  for (int b : rewritten)
    files += a.buffers[static_cast<std::size_t>(b)].source == Source::File;
  std::vector<GltfOutput> out(1);
  for (int b : rewritten)
  {
    Buffer& buf = a.buffers[static_cast<std::size_t>(b)];
    ojson& j = a.doc["buffers"][static_cast<std::size_t>(b)];
    if (buf.source == Source::DataUri)
      j["uri"] = buf.uri.substr(0, buf.uri.find(',') + 1) + Base64Encode(buf.bytes);
    else if (buf.source == Source::File)
    {
      const std::string file = stem + (files > 1 ? "-" + std::to_string(b) : "") + ".bin";
      j["uri"] = PercentEncoded(file);
      out.push_back({ folder + file, buf.bytes });
    }
  }
  out[0].path = copy;
  if (a.glb)
  {
    const bool chunk = !a.buffers.empty() && a.buffers[0].source == Source::GlbChunk;
    out[0].bytes = Glb(Dump(a.doc, -1), chunk ? &a.buffers[0].bytes : nullptr, a.other_chunks);
  }
  else
    out[0].bytes = Dump(a.doc, bytes.find('\n') != std::string::npos ? 2 : -1) + "\n";
  return out;
}

std::vector<std::string> GltfCompanionNames(const std::string& bytes, const std::string& name)
{
  Asset a = Load(bytes, name, ReadLimits());
  Decompress(a, ReadLimits());
  const Scene s = Flatten(a, ReadLimits());
  const std::set<int> rewritten = RewrittenBuffers(a, Targets(a, s, nullptr));
  std::vector<std::string> out;
  auto add = [&](const ojson& uri)
  {
    if (!uri.is_string() || uri.get<std::string>().rfind("data:", 0) == 0)
      return;
    const std::string rel = CompanionRelativeName(PercentDecoded(uri.get<std::string>()));
    if (!rel.empty() && std::find(out.begin(), out.end(), rel) == out.end())
      out.push_back(rel);
  };
  for (std::size_t b = 0; b < a.buffers.size(); ++b)
    if (a.buffers[b].source == Source::File && !rewritten.count(static_cast<int>(b)))
      add(a.doc["buffers"][b]["uri"]);
  if (a.doc.contains("images") && a.doc["images"].is_array())
    for (const auto& im : a.doc["images"])
      if (im.is_object() && im.contains("uri"))
        add(im["uri"]);
  return out;
}

namespace
{
// A new asset's JSON and binary buffer for a mesh.
std::pair<ojson, std::string> NewAsset(const PolygonMesh& mesh)
{
  std::string bin;
  const std::size_t nv = mesh.num_vertices();
  double lo[3] = { 0, 0, 0 }, hi[3] = { 0, 0, 0 };
  for (std::size_t i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c)
    {
      const float f = static_cast<float>(mesh.xyz[3 * i + static_cast<std::size_t>(c)]);
      lo[c] = i ? std::min(lo[c], double(f)) : f;
      hi[c] = i ? std::max(hi[c], double(f)) : f;
      bin.append(reinterpret_cast<const char*>(&f), 4);
    }
  std::size_t corners = 0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    for (Index k = mesh.offsets[f] + 1; k + 1 < mesh.offsets[f + 1]; ++k)
    {
      for (Index v : { mesh.conn[static_cast<std::size_t>(mesh.offsets[f])],
             mesh.conn[static_cast<std::size_t>(k)],
             mesh.conn[static_cast<std::size_t>(k + 1)] })
      {
        const auto u = static_cast<std::uint32_t>(v);
        bin.append(reinterpret_cast<const char*>(&u), 4);
      }
      corners += 3;
    }
  ojson doc = { { "asset", { { "version", "2.0" }, { "generator", "MeshMark" } } },
    { "scene", 0 },
    { "scenes", ojson::array({ { { "nodes", ojson::array({ 0 }) } } }) },
    { "nodes", ojson::array({ { { "mesh", 0 } } }) },
    { "meshes",
      ojson::array({ { { "primitives",
        ojson::array({ { { "attributes", { { "POSITION", 0 } } },
          { "indices", 1 },
          { "mode", 4 } } }) } } }) },
    { "accessors",
      ojson::array({ { { "bufferView", 0 },
                       { "componentType", 5126 },
                       { "count", nv },
                       { "type", "VEC3" },
                       { "min", { lo[0], lo[1], lo[2] } },
                       { "max", { hi[0], hi[1], hi[2] } } },
        { { "bufferView", 1 },
          { "componentType", 5125 },
          { "count", corners },
          { "type", "SCALAR" } } }) },
    { "bufferViews",
      ojson::array(
        { { { "buffer", 0 }, { "byteOffset", 0 }, { "byteLength", 12 * nv }, { "target", 34962 } },
          { { "buffer", 0 },
            { "byteOffset", 12 * nv },
            { "byteLength", 4 * corners },
            { "target", 34963 } } }) },
    { "buffers", ojson::array({ { { "byteLength", bin.size() } } }) } };
  return { doc, bin };
}
} // namespace

std::string FormatGlb(const PolygonMesh& mesh)
{
  auto [doc, bin] = NewAsset(mesh);
  return Glb(Dump(doc, -1), &bin, {});
}

std::string FormatGltf(const PolygonMesh& mesh)
{
  auto [doc, bin] = NewAsset(mesh);
  doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + Base64Encode(bin);
  return Dump(doc, 2) + "\n";
}
} // namespace meshmark
