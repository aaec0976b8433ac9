// SPDX-License-Identifier: GPL-3.0-or-later
// 3MF through lib3mf 1.8's C interface (threemf.h).
#include "formats/threemf.h"

#include "mesh/vec3.h"

#include <Model/COM/NMR_DLLInterfaces.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace meshmark
{
namespace
{
using Affine = std::array<double, 12>; // row-major 3 x 4: x' = A[0..2] . x + A[3], ...

// A lib3mf object, released when it goes.
class Handle
{
public:
  Handle() = default;
  explicit Handle(NMR::PLib3MFBase* p)
    : P(p)
  {
  }
  Handle(Handle&& o) noexcept
    : P(o.P)
  {
    o.P = nullptr;
  }
  Handle& operator=(Handle&& o) noexcept
  {
    std::swap(P, o.P);
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle()
  {
    if (P)
      NMR::lib3mf_release(P);
  }
  NMR::PLib3MFBase* get() const { return P; }
  NMR::PLib3MFBase** out() { return &P; }

private:
  NMR::PLib3MFBase* P = nullptr;
};

// Throws InputError with lib3mf's message when a call failed.
void Check(LIB3MFRESULT r, NMR::PLib3MFBase* from, const std::string& name, const char* what)
{
  if (r == LIB3MF_OK)
    return;
  std::string message = what;
  DWORD code = 0;
  LPCSTR text = nullptr;
  if (from && NMR::lib3mf_getlasterror(from, &code, &text) == LIB3MF_OK && text && *text)
    message += std::string(": ") + text;
  throw InputError(name + ": " + message);
}

Affine Identity()
{
  return { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0 };
}

Affine FromLib3mf(const NMR::MODELTRANSFORM& t, const std::string& name)
{
  Affine a;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
    {
      a[static_cast<std::size_t>(4 * r + c)] = t.m_fFields[r][c];
      if (!std::isfinite(a[static_cast<std::size_t>(4 * r + c)]))
        throw InputError(name + ": a transform that is not finite");
    }
  return a;
}

// a after b: x -> a(b(x)).
Affine Compose(const Affine& a, const Affine& b)
{
  Affine m{};
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k)
        m[static_cast<std::size_t>(4 * r + c)] +=
          a[static_cast<std::size_t>(4 * r + k)] * b[static_cast<std::size_t>(4 * k + c)];
    double t = a[static_cast<std::size_t>(4 * r + 3)];
    for (int k = 0; k < 3; ++k)
      t += a[static_cast<std::size_t>(4 * r + k)] * b[static_cast<std::size_t>(4 * k + 3)];
    m[static_cast<std::size_t>(4 * r + 3)] = t;
  }
  return m;
}

bool InverseLinear(const Affine& a, std::array<double, 9>& inv)
{
  const std::array<double, 9> l{ a[0], a[1], a[2], a[4], a[5], a[6], a[8], a[9], a[10] };
  return Inverse3x3(l, inv);
}

// One mesh object reached by one path of the build.
struct Block
{
  DWORD object = 0;
  Affine world{};
  std::size_t first = 0, count = 0;
};

struct Model
{
  Handle model;
  std::map<DWORD, Handle> meshes; // by resource id
  std::map<DWORD, std::vector<NMR::MODELMESHVERTEX>> vertices;
  std::vector<Block> blocks;
  MeshData mesh;
};

class Loader
{
public:
  Loader(const std::string& bytes, const std::string& name, const ReadLimits& limits)
    : Bytes(bytes.begin(), bytes.end())
    , Name(name)
    , Limits(limits)
  {
  }

  Model Run()
  {
    Check(NMR::lib3mf_createmodel(M.model.out()), nullptr, Name, "lib3mf could not make a model");
    Handle reader;
    Check(NMR::lib3mf_model_queryreader(M.model.get(), "3mf", reader.out()),
      M.model.get(),
      Name,
      "no 3MF reader");
    // Attachments lib3mf keeps only when their relationship types are
    // registered before reading.
    for (const char* rel : { "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dtexture",
           "http://schemas.openxmlformats.org/package/2006/relationships/metadata/thumbnail",
           "http://schemas.microsoft.com/3dmanufacturing/2013/01/printticket" })
      Check(NMR::lib3mf_reader_addrelationtoreadutf8(reader.get(), rel),
        reader.get(),
        Name,
        "lib3mf refused a relationship type");
    if (Bytes.empty())
      throw InputError(Name + ": empty file");
    Check(NMR::lib3mf_reader_readfrombuffer(reader.get(), Bytes.data(), Bytes.size()),
      reader.get(),
      Name,
      "not a 3MF file lib3mf reads");
    Handle items;
    Check(NMR::lib3mf_model_getbuilditems(M.model.get(), items.out()),
      M.model.get(),
      Name,
      "no build items");
    BOOL more = false;
    while (NMR::lib3mf_builditemiterator_movenext(items.get(), &more) == LIB3MF_OK && more)
    {
      Handle item, object;
      Check(NMR::lib3mf_builditemiterator_getcurrent(items.get(), item.out()),
        items.get(),
        Name,
        "a build item");
      Check(NMR::lib3mf_builditem_getobjectresource(item.get(), object.out()),
        item.get(),
        Name,
        "a build item's object");
      NMR::MODELTRANSFORM t;
      Check(NMR::lib3mf_builditem_getobjecttransform(item.get(), &t),
        item.get(),
        Name,
        "a build item's transform");
      Visit(object, FromLib3mf(t, Name), 0);
    }
    M.mesh.polys.offsets.reserve(M.mesh.polys.conn.size() / 3 + 1);
    for (std::size_t f = 1; f <= M.mesh.polys.conn.size() / 3; ++f)
      M.mesh.polys.offsets.push_back(static_cast<Index>(3 * f));
    return std::move(M);
  }

private:
  void Visit(Handle& object, const Affine& world, int depth)
  {
    if (depth > 32)
      throw InputError(Name + ": components nest deeper than 32 levels (a cycle?)");
    DWORD id = 0;
    Check(
      NMR::lib3mf_resource_getresourceid(object.get(), &id), object.get(), Name, "an object's id");
    BOOL isMesh = false, isComponents = false;
    Check(NMR::lib3mf_object_ismeshobject(object.get(), &isMesh),
      object.get(),
      Name,
      "an object's kind");
    Check(NMR::lib3mf_object_iscomponentsobject(object.get(), &isComponents),
      object.get(),
      Name,
      "an object's kind");
    if (isMesh)
      return Mesh(object, id, world);
    if (!isComponents)
      return;
    DWORD n = 0;
    Check(NMR::lib3mf_componentsobject_getcomponentcount(object.get(), &n),
      object.get(),
      Name,
      "components");
    for (DWORD i = 0; i < n; ++i)
    {
      Handle component, child;
      Check(NMR::lib3mf_componentsobject_getcomponent(object.get(), i, component.out()),
        object.get(),
        Name,
        "a component");
      Check(NMR::lib3mf_component_getobjectresource(component.get(), child.out()),
        component.get(),
        Name,
        "a component's object");
      NMR::MODELTRANSFORM t;
      Check(NMR::lib3mf_component_gettransform(component.get(), &t),
        component.get(),
        Name,
        "a component's transform");
      Visit(child, Compose(world, FromLib3mf(t, Name)), depth + 1);
    }
  }

  void Mesh(Handle& object, DWORD id, const Affine& world)
  {
    DWORD nv = 0, nt = 0;
    Check(NMR::lib3mf_meshobject_getvertexcount(object.get(), &nv),
      object.get(),
      Name,
      "a mesh's vertices");
    Check(NMR::lib3mf_meshobject_gettrianglecount(object.get(), &nt),
      object.get(),
      Name,
      "a mesh's triangles");
    if (M.mesh.num_points() + nv > Limits.max_vertices ||
        M.mesh.polys.conn.size() / 3 + nt > Limits.MaxFaces())
      throw InputError(Name + ": more vertices or triangles than the limits");
    if (!M.vertices.count(id))
    {
      std::vector<NMR::MODELMESHVERTEX> v(nv);
      DWORD got = 0;
      if (nv)
        Check(NMR::lib3mf_meshobject_getvertices(object.get(), v.data(), nv, &got),
          object.get(),
          Name,
          "a mesh's vertices");
      M.vertices[id] = std::move(v);
      Handle keep;
      *keep.out() = object.get();
      *object.out() = nullptr; // the model's map keeps it
      M.meshes.emplace(id, std::move(keep));
    }
    const auto& v = M.vertices[id];
    Block b{ id, world, M.mesh.num_points(), nv };
    for (DWORD i = 0; i < nv; ++i)
      for (int r = 0; r < 3; ++r)
      {
        const float* p = v[i].m_fPosition;
        M.mesh.xyz.push_back(world[static_cast<std::size_t>(4 * r)] * p[0] +
                             world[static_cast<std::size_t>(4 * r + 1)] * p[1] +
                             world[static_cast<std::size_t>(4 * r + 2)] * p[2] +
                             world[static_cast<std::size_t>(4 * r + 3)]);
      }
    std::vector<NMR::MODELMESHTRIANGLE> t(nt);
    DWORD got = 0;
    NMR::PLib3MFBase* mesh = M.meshes.at(id).get();
    if (nt)
      Check(NMR::lib3mf_meshobject_gettriangleindices(mesh, t.data(), nt, &got),
        mesh,
        Name,
        "a mesh's triangles");
    for (const auto& tri : t)
      for (int c = 0; c < 3; ++c)
      {
        if (tri.m_nIndices[c] >= nv)
          throw InputError(Name + ": a triangle names vertex " + std::to_string(tri.m_nIndices[c]) +
                           " of " + std::to_string(nv));
        M.mesh.polys.conn.push_back(static_cast<Index>(b.first + tri.m_nIndices[c]));
      }
    M.blocks.push_back(b);
  }

  std::vector<BYTE> Bytes;
  const std::string& Name;
  const ReadLimits& Limits;
  Model M;
};

// A UUID made of seed and n (FNV-1a), in the form of a version-4 one.
std::string DerivedUuid(std::uint64_t seed, std::uint64_t n)
{
  auto mix = [](std::uint64_t h, std::uint64_t v)
  {
    for (int k = 0; k < 8; ++k)
    {
      h ^= (v >> (8 * k)) & 0xFF;
      h *= 0x100000001b3ULL;
    }
    return h;
  };
  const std::uint64_t a = mix(mix(0xcbf29ce484222325ULL, seed), n), b = mix(a, ~n);
  char buf[40];
  std::snprintf(buf,
    sizeof buf,
    "%08x-%04x-4%03x-%04x-%012llx",
    static_cast<unsigned>(a >> 32),
    static_cast<unsigned>((a >> 16) & 0xFFFF),
    static_cast<unsigned>(a & 0xFFF),
    static_cast<unsigned>(0x8000 | ((b >> 48) & 0x3FFF)),
    static_cast<unsigned long long>(b & 0xFFFFFFFFFFFFULL));
  return buf;
}

// The UUIDs of a model's build, build items, objects and components, in
// that order, with a setter each.
struct UuidSlot
{
  std::string uuid;
  std::function<LIB3MFRESULT(const char*)> set;
};

std::vector<UuidSlot> Uuids(NMR::PLib3MFBase* model,
  std::vector<Handle>& keep,
  const std::string& name)
{
  std::vector<UuidSlot> out;
  auto add = [&](auto get, auto set, NMR::PLib3MFBase* h)
  {
    char buf[64] = { 0 };
    BOOL has = false;
    if (get(h, &has, buf) != LIB3MF_OK || !has)
      buf[0] = 0;
    out.push_back({ buf, [set, h](const char* u) { return set(h, u); } });
  };
  add(NMR::lib3mf_model_getbuilduuidutf8, NMR::lib3mf_model_setbuilduuidutf8, model);
  Handle items;
  Check(NMR::lib3mf_model_getbuilditems(model, items.out()), model, name, "no build items");
  BOOL more = false;
  while (NMR::lib3mf_builditemiterator_movenext(items.get(), &more) == LIB3MF_OK && more)
  {
    keep.emplace_back();
    Check(NMR::lib3mf_builditemiterator_getcurrent(items.get(), keep.back().out()),
      items.get(),
      name,
      "a build item");
    add(NMR::lib3mf_builditem_getuuidutf8, NMR::lib3mf_builditem_setuuidutf8, keep.back().get());
  }
  Handle objects;
  Check(NMR::lib3mf_model_getobjects(model, objects.out()), model, name, "no objects");
  while (NMR::lib3mf_resourceiterator_movenext(objects.get(), &more) == LIB3MF_OK && more)
  {
    keep.emplace_back();
    Check(NMR::lib3mf_resourceiterator_getcurrent(objects.get(), keep.back().out()),
      objects.get(),
      name,
      "an object");
    NMR::PLib3MFBase* object = keep.back().get();
    add(NMR::lib3mf_object_getuuidutf8, NMR::lib3mf_object_setuuidutf8, object);
    BOOL isComponents = false;
    DWORD count = 0;
    if (NMR::lib3mf_object_iscomponentsobject(object, &isComponents) == LIB3MF_OK && isComponents &&
        NMR::lib3mf_componentsobject_getcomponentcount(object, &count) == LIB3MF_OK)
      for (DWORD i = 0; i < count; ++i)
      {
        keep.emplace_back();
        Check(NMR::lib3mf_componentsobject_getcomponent(object, i, keep.back().out()),
          object,
          name,
          "a component");
        add(
          NMR::lib3mf_component_getuuidutf8, NMR::lib3mf_component_setuuidutf8, keep.back().get());
      }
  }
  return out;
}

// lib3mf gives a model's build, build items, objects and components a
// random UUID where the file has none, and every one in a new model. Each
// UUID that differs from the one in `reference` (the same file read again;
// none for a new model) is one lib3mf made up: it is replaced by one
// derived from seed and its place, so that the same input gives the same
// bytes.
void DeterministicUuids(NMR::PLib3MFBase* model,
  NMR::PLib3MFBase* reference,
  std::uint64_t seed,
  const std::string& name)
{
  std::vector<Handle> keep;
  std::vector<UuidSlot> slots = Uuids(model, keep, name), ref;
  if (reference)
    ref = Uuids(reference, keep, name);
  for (std::size_t n = 0; n < slots.size(); ++n)
    if (!reference || n >= ref.size() || ref[n].uuid != slots[n].uuid || slots[n].uuid.empty())
      Check(slots[n].set(DerivedUuid(seed, n).c_str()), model, name, "lib3mf refused a UUID");
}

// The model as 3MF bytes, the UUIDs lib3mf made up derived from seed.
std::string Written(NMR::PLib3MFBase* model,
  NMR::PLib3MFBase* reference,
  const std::string& name,
  std::uint64_t seed)
{
  DeterministicUuids(model, reference, seed, name);
  Handle writer;
  Check(NMR::lib3mf_model_querywriter(model, "3mf", writer.out()), model, name, "no 3MF writer");
  ULONG64 size = 0;
  Check(NMR::lib3mf_writer_getstreamsize(writer.get(), &size),
    writer.get(),
    name,
    "lib3mf could not write the model");
  std::string out(size, '\0');
  Check(NMR::lib3mf_writer_writetobuffer(writer.get(), reinterpret_cast<BYTE*>(out.data()), size),
    writer.get(),
    name,
    "lib3mf could not write the model");
  return out;
}
} // namespace

MeshData ParseThreeMf(const std::string& bytes, const std::string& name, const ReadLimits& limits)
{
  MeshData m = Loader(bytes, name, limits).Run().mesh;
  if (m.xyz.empty())
    throw InputError(name + ": no mesh object in the build");
  return m;
}

std::string PatchThreeMf(const std::string& bytes,
  const std::string& name,
  const std::vector<double>& xyz,
  const ReadLimits& limits)
{
  Model m = Loader(bytes, name, limits).Run();
  if (xyz.size() != m.mesh.xyz.size())
    throw std::invalid_argument(name + ": " + std::to_string(xyz.size() / 3) +
                                " points for a 3MF build of " +
                                std::to_string(m.mesh.num_points()));
  std::map<DWORD, std::pair<std::vector<double>, std::vector<int>>> moves;
  for (const Block& b : m.blocks)
  {
    auto& [sum, uses] = moves[b.object];
    sum.resize(3 * b.count, 0.0);
    uses.resize(b.count, 0);
    std::array<double, 9> inv;
    if (!InverseLinear(b.world, inv))
      continue;
    for (std::size_t i = 0; i < b.count; ++i)
    {
      const std::size_t g = 3 * (b.first + i);
      const double d[3] = {
        xyz[g] - m.mesh.xyz[g], xyz[g + 1] - m.mesh.xyz[g + 1], xyz[g + 2] - m.mesh.xyz[g + 2]
      };
      for (std::size_t r = 0; r < 3; ++r)
        sum[3 * i + r] += inv[3 * r] * d[0] + inv[3 * r + 1] * d[1] + inv[3 * r + 2] * d[2];
      ++uses[i];
    }
  }
  for (auto& [id, move] : moves)
  {
    auto& v = m.vertices.at(id);
    NMR::PLib3MFBase* mesh = m.meshes.at(id).get();
    for (std::size_t i = 0; i < v.size(); ++i)
    {
      if (move.second[i] == 0)
        continue;
      bool moved = false;
      for (int c = 0; c < 3; ++c)
        if (move.first[3 * i + static_cast<std::size_t>(c)] != 0)
        {
          v[i].m_fPosition[c] = static_cast<float>(
            v[i].m_fPosition[c] + move.first[3 * i + static_cast<std::size_t>(c)] / move.second[i]);
          moved = true;
        }
      if (moved)
        Check(NMR::lib3mf_meshobject_setvertex(mesh, static_cast<DWORD>(i), &v[i]),
          mesh,
          name,
          "lib3mf refused a vertex");
    }
  }
  std::uint64_t seed = 0xcbf29ce484222325ULL; // FNV-1a of the input
  for (unsigned char c : bytes)
    seed = (seed ^ c) * 0x100000001b3ULL;
  const Model again = Loader(bytes, name, limits).Run();
  return Written(m.model.get(), again.model.get(), name, seed);
}

std::string FormatThreeMf(const PolygonMesh& mesh)
{
  const std::string name = "the new 3MF model";
  Handle model, object, item;
  Check(NMR::lib3mf_createmodel(model.out()), nullptr, name, "lib3mf could not make a model");
  Check(NMR::lib3mf_model_addmeshobject(model.get(), object.out()),
    model.get(),
    name,
    "lib3mf could not add a mesh");
  std::vector<NMR::MODELMESHVERTEX> v(mesh.num_vertices());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 3; ++c)
      v[i].m_fPosition[c] = static_cast<float>(mesh.xyz[3 * i + static_cast<std::size_t>(c)]);
  std::vector<NMR::MODELMESHTRIANGLE> t;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f)
    for (Index k = mesh.offsets[f] + 1; k + 1 < mesh.offsets[f + 1]; ++k)
      t.push_back({ { static_cast<DWORD>(mesh.conn[static_cast<std::size_t>(mesh.offsets[f])]),
        static_cast<DWORD>(mesh.conn[static_cast<std::size_t>(k)]),
        static_cast<DWORD>(mesh.conn[static_cast<std::size_t>(k + 1)]) } });
  Check(
    NMR::lib3mf_meshobject_setgeometry(
      object.get(), v.data(), static_cast<DWORD>(v.size()), t.data(), static_cast<DWORD>(t.size())),
    object.get(),
    name,
    "lib3mf refused the mesh");
  Check(NMR::lib3mf_model_addbuilditem(model.get(), object.get(), nullptr, item.out()),
    model.get(),
    name,
    "lib3mf could not add a build item");
  return Written(model.get(), nullptr, name, v.size() * 31 + t.size());
}
} // namespace meshmark
