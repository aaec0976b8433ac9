// SPDX-License-Identifier: GPL-3.0-or-later
// The stage registry: every folder of filters describes its stages once
// (filters/<folder>/<folder>_stages.cpp: type, VTK class, ports and
// parameters, each parameter bound to its VTK property's setter and getter
// by name, MM_BIND), and the methods' embed and extract stages come from
// their descriptions (method_description.h) with the classes their folder
// binds. The `meshmark run` registry, `meshmark stages` and the ParaView
// plugin's XML read these.
#include "stage_bindings.h"
#include "stage_registry.h"

#include "description/method_description.h"
#include "vtkAlgorithm.h"
#include "vtkSmartPointer.h"

#include <cctype>
#include <limits>
#include <stdexcept>

namespace meshmark
{
namespace detail
{
// The properties every method filter has.
Bindings EmbedCommon()
{
  return { MM_BIND_SECRET(vtkMeshMarkEmbedFilter, KeyBytes),
    MM_BIND(vtkMeshMarkEmbedFilter, KeyFile),
    MM_BIND(vtkMeshMarkEmbedFilter, PayloadHex),
    MM_BIND(vtkMeshMarkEmbedFilter, NumberOfBits),
    MM_BIND(vtkMeshMarkEmbedFilter, ErrorCorrection),
    MM_BIND(vtkMeshMarkEmbedFilter, Strength),
    MM_BIND(vtkMeshMarkEmbedFilter, Diagnostics) };
}
Bindings ExtractCommon()
{
  return { MM_BIND_SECRET(vtkMeshMarkExtractFilter, KeyBytes),
    MM_BIND(vtkMeshMarkExtractFilter, KeyFile),
    MM_BIND(vtkMeshMarkExtractFilter, NumberOfBits),
    MM_BIND(vtkMeshMarkExtractFilter, ErrorCorrection),
    MM_BIND(vtkMeshMarkExtractFilter, Strength),
    MM_BIND(vtkMeshMarkExtractFilter, ExpectedPayloadHex),
    MM_BIND(vtkMeshMarkExtractFilter, FalseAlarm) };
}
Bindings With(Bindings a, const Bindings& b)
{
  a.insert(b.begin(), b.end());
  return a;
}

void StageFolder::Add(StageDescription d,
  std::function<vtkSmartPointer<vtkAlgorithm>()> make,
  const Bindings& props)
{
  StageEntry e;
  for (const auto& p : d.params)
  {
    auto b = props.find(p.property);
    if (b == props.end())
      throw std::logic_error(
        "stage " + d.type + ": no binding for the property " + p.property + " of " + p.name);
    e.bindings[p.name] = b->second;
  }
  for (AttackSpec& a : d.attacks)
    a.stage = d.type;
  e.description = std::move(d);
  e.make = std::move(make);
  stages.push_back(std::move(e));
}

PortDescription Port(const char* name, const char* help, bool optional)
{
  return { name, help, optional };
}

StageDescription Stage(const char* type,
  const char* vtk_class,
  const char* label,
  const char* help,
  std::vector<ParamDescription> params)
{
  StageDescription d;
  d.type = type;
  d.vtk_class = vtk_class;
  d.label = std::string("MeshMark ") + label;
  d.help = help;
  d.inputs = { Port("Input", "a triangle mesh") };
  d.outputs = { Port("Output", "the mesh") };
  d.params = std::move(params);
  return d;
}

ParamDescription WrittenFile(ParamDescription p)
{
  p.written = true;
  return p;
}

namespace
{
class Registry
{
public:
  void Add(StageEntry e)
  {
    const std::string type = e.description.type;
    if (!Entries.emplace(type, std::move(e)).second)
      throw std::logic_error("stage " + type + " described twice");
    Order.push_back(type);
  }
  std::map<std::string, StageEntry> Entries;
  std::vector<std::string> Order;
};

// "geodesic-var" -> "Geodesic Var".
std::string Title(const std::string& name)
{
  std::string o;
  bool up = true;
  for (char c : name)
  {
    if (c == '-')
    {
      o += ' ';
      up = true;
      continue;
    }
    o += up ? static_cast<char>(std::toupper(static_cast<unsigned char>(c))) : c;
    up = false;
  }
  return o;
}

// The embed and extract stages of the methods whose classes the folder binds
// (in the order of Methods()); `done` counts the methods given stages.
void AddMethodStages(Registry& r, const MethodClasses& classes, std::size_t& done)
{
  for (const MethodDescription& m : Methods())
  {
    if (!classes.count(m.embed_class) && !classes.count(m.extract_class))
      continue;
    for (ParamUse use : { ParamUse::Embed, ParamUse::Extract })
    {
      const bool embed = use == ParamUse::Embed;
      const std::string cls = embed ? m.embed_class : m.extract_class;
      auto c = classes.find(cls);
      if (c == classes.end())
        throw std::logic_error("method " + m.name + ": no stage binding for " + cls);
      StageDescription d;
      d.type = embed ? m.EmbedStage() : m.ExtractStage();
      d.vtk_class = cls;
      d.method = m.name;
      d.label = "MeshMark " + Title(m.name) + (embed ? " Embed" : " Extract");
      d.help =
        embed ? m.title + " (embedding)"
              : (m.blind ? "blind extraction: " : "extraction with the owner's record: ") + m.title;
      d.inputs = { Port("Input", embed ? "the mesh to mark" : "the suspect mesh") };
      if (embed)
        d.outputs = { Port("Output", "the watermarked mesh: moved points, nothing added"),
          Port("Diagnostics", "the same with diagnostic arrays (with diagnostics on)") };
      else
        d.outputs = { Port(
          "Output", "the input with the regions read and the results as field data") };
      d.params = m.StageParams(use);
      const MethodClass& mc = c->second;
      if (mc.has_variant) // the class's Variant, set by the description
        d.fixed = { { "Variant", std::to_string(m.variant) } };
      if (!m.blind && !embed)
        d.failure = RunError::Input; // the record, or a mesh that does not match it
      const int variant = m.variant;
      StageFolder one;
      one.Add(
        d, [make = mc.make, variant] { return make(variant); }, mc.props);
      r.Add(std::move(one.stages.front()));
    }
    ++done;
  }
}

// Each folder's method stages, then its other stages, folder by folder.
Registry MakeRegistry()
{
  Registry r;
  std::size_t methods = 0;
  for (StageFolderFunction describe : StageFolderFunctions())
  {
    StageFolder folder;
    describe(folder);
    AddMethodStages(r, folder.classes, methods);
    for (StageEntry& e : folder.stages)
      r.Add(std::move(e));
  }
  if (methods != Methods().size())
    throw std::logic_error("a method's classes are bound by no folder of filters");
  return r;
}

const Registry& TheRegistry()
{
  static const Registry r = MakeRegistry();
  return r;
}
} // namespace

const StageEntry& FindStageEntry(const std::string& type, const std::string& at)
{
  const Registry& r = TheRegistry();
  auto it = r.Entries.find(type);
  if (it == r.Entries.end())
  {
    std::string known;
    for (const auto& t : r.Order)
      known += (known.empty() ? "" : ", ") + t;
    throw PipelineError(at + ": unknown stage type '" + type + "' (known: " + known + ")");
  }
  return it->second;
}
} // namespace detail

const std::vector<StageDescription>& StageDescriptions()
{
  static const std::vector<StageDescription> all = []
  {
    std::vector<StageDescription> v;
    const auto& r = detail::TheRegistry();
    for (const auto& t : r.Order)
      v.push_back(r.Entries.at(t).description);
    return v;
  }();
  return all;
}

const StageDescription& GetStageDescription(const std::string& type)
{
  return detail::FindStageEntry(type, "stage").description;
}

const ParamDescription* StageDescription::FindParam(const std::string& n) const
{
  for (const auto& p : params)
    if (p.name == n)
      return &p;
  return nullptr;
}

std::string StageParameterValue(vtkAlgorithm* stage,
  const std::string& type,
  const std::string& name)
{
  const detail::StageEntry& e = detail::FindStageEntry(type, "stage");
  auto b = e.bindings.find(name);
  const ParamDescription* d = e.description.FindParam(name);
  if (b == e.bindings.end() || !d)
    throw PipelineError("stage " + type + ": no parameter '" + name + "'");
  if (!b->second.get)
    throw PipelineError("stage " + type + ": parameter '" + name + "' is secret");
  return b->second.get(stage, *d);
}
} // namespace meshmark
