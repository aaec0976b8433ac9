// SPDX-License-Identifier: GPL-3.0-or-later
#include "pipeline.h"

#include "formats/file_policy.h"
#include "formats/safe_output.h"
#include "formats/text.h"

#include "crypto/stage_key.h"
#include "mesh/mesh_types.h"
#include "stage_registry.h"
#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkCallbackCommand.h"
#include "vtkDataArray.h"
#include "vtkMeshMarkErrorObserver.h"
#include "vtkMeshMarkMethodFilter.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <set>
#include <unistd.h>

namespace meshmark
{
namespace
{
using detail::StageEntry;

void SetStageParam(const StageEntry& st,
  vtkAlgorithm* algo,
  const std::string& name,
  const std::string& value,
  const std::string& at)
{
  const ParamDescription* d = st.description.FindParam(name);
  if (!d)
  {
    std::string known;
    for (const auto& p : st.description.params)
      known += (known.empty() ? "" : ", ") + p.name;
    throw PipelineError(
      at + ": unknown parameter '" + name + "' (known: " + (known.empty() ? "none" : known) + ")");
  }
  try
  {
    st.bindings.at(name).set(algo, *d, d->Check(value));
  }
  catch (const std::invalid_argument& e)
  {
    throw PipelineError(at + ": parameter " + e.what());
  }
}

// The variable that holds the key (meshmark run --key-file sets it): it
// is expanded only in a key parameter, so that its bytes can reach no file
// name, message or other parameter.
constexpr const char* kKeyVariable = "key";
// A keyed stage's key file parameter: read as the key and as nothing else.
constexpr const char* kKeyFileParam = "key_file";

// ${var} and ${var:-default} substitution; `whole_unset` tells whether the
// value was exactly one reference to an unset variable without default.
// secret: the value is a key parameter's (the only place ${key} expands).
// Messages never quote the value (it may hold what a variable expanded to).
std::string Substitute(const std::string& s,
  const Variables& vars,
  bool& whole_unset,
  const std::string& where,
  bool secret = false)
{
  whole_unset = false;
  std::string out;
  std::size_t i = 0;
  while (i < s.size())
  {
    if (s.compare(i, 2, "${") != 0)
    {
      out.push_back(s[i++]);
      continue;
    }
    const std::size_t close = s.find('}', i);
    if (close == std::string::npos)
      throw PipelineError(where + ": unterminated '${'");
    std::string ref = s.substr(i + 2, close - i - 2);
    std::string def;
    bool hasDefault = false;
    const std::size_t dash = ref.find(":-");
    if (dash != std::string::npos)
    {
      def = ref.substr(dash + 2);
      ref = ref.substr(0, dash);
      hasDefault = true;
    }
    if (ref == kKeyVariable && !secret)
      throw PipelineError(where + ": ${" + ref +
                          "} may be used only in a key parameter (\"key\"), never in a file "
                          "name, a type, an input or another parameter");
    auto it = vars.find(ref);
    if (it != vars.end())
      out += it->second;
    else if (hasDefault)
      out += def;
    else if (i == 0 && close + 1 == s.size())
    {
      whole_unset = true;
      return "";
    }
    else
      throw PipelineError(where + ": variable '" + ref + "' is not set");
    i = close + 1;
  }
  return out;
}

// Wall time of one stage's own work (its RequestData: VTK brackets it with
// StartEvent and EndEvent; the stages upstream are not included). The
// pairs may nest (a writer fires its own inside the executive's).
class StageTimer : public vtkCommand
{
public:
  static StageTimer* New() { return new StageTimer; }
  double Seconds = 0;
  int Depth = 0;
  std::chrono::steady_clock::time_point Start;
  void Execute(vtkObject*, unsigned long event, void*) override
  {
    if (event == vtkCommand::StartEvent && Depth++ == 0)
      Start = std::chrono::steady_clock::now();
    else if (event == vtkCommand::EndEvent && Depth > 0 && --Depth == 0)
      Seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
  }
};

class ProgressPrinter : public vtkCommand
{
public:
  static ProgressPrinter* New() { return new ProgressPrinter; }
  std::string Label;
  bool Tty = false;
  std::chrono::steady_clock::time_point Start;
  int LastPercent = -1;
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::StartEvent)
    {
      Start = std::chrono::steady_clock::now();
      LastPercent = -1;
    }
    else if (event == vtkCommand::ProgressEvent && Tty)
    {
      const int pc = static_cast<int>(100.0 * *static_cast<double*>(data));
      if (pc != LastPercent)
      {
        std::fprintf(stderr, "\r%-24s %3d%%", Label.c_str(), pc);
        LastPercent = pc;
      }
    }
    else if (event == vtkCommand::EndEvent)
    {
      const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - Start).count();
      if (Tty)
        std::fprintf(stderr, "\r%-24s done %.2f s\n", Label.c_str(), s);
      else if (s > 1.0)
        std::fprintf(stderr, "%s: done in %.1f s\n", Label.c_str(), s);
    }
  }
};
} // namespace

std::set<std::string> VariablesUsed(const nlohmann::json& description)
{
  std::set<std::string> names;
  // Iteratively (a description is depth-bounded, but no recursion is needed).
  std::vector<const nlohmann::json*> todo{ &description };
  while (!todo.empty())
  {
    const nlohmann::json* j = todo.back();
    todo.pop_back();
    if (j->is_string())
    {
      const std::string& t = j->get_ref<const std::string&>();
      for (std::size_t at = t.find("${"); at != std::string::npos; at = t.find("${", at + 2))
      {
        const std::size_t close = t.find('}', at);
        if (close == std::string::npos)
          break;
        const std::string ref = t.substr(at + 2, close - at - 2);
        names.insert(ref.substr(0, ref.find(":-")));
      }
    }
    else if (j->is_structured())
      for (const auto& child : *j)
        todo.push_back(&child);
  }
  return names;
}

vtkSmartPointer<vtkAlgorithm> MakeStage(const std::string& type,
  const std::map<std::string, std::string>& params)
{
  const std::string at = "stage " + type;
  const StageEntry& st = detail::FindStageEntry(type, at);
  vtkSmartPointer<vtkAlgorithm> algo = st.make();
  for (const auto& kv : params)
    SetStageParam(st, algo, kv.first, kv.second, at);
  return algo;
}

struct Pipeline::Impl
{
  struct Node
  {
    std::string id, type;
    vtkSmartPointer<vtkAlgorithm> algo;
    vtkSmartPointer<vtkMeshMarkErrorObserver> errors;
    vtkSmartPointer<StageTimer> timer;
    RunError::Kind failure;
    bool consumed = false;
  };
  std::string name;
  std::vector<Node> nodes;
  std::vector<std::string> warnings;
  // Every file a stage reads or writes, for the aliasing check.
  struct FileUse
  {
    std::string at, param, path;
    bool written;
  };
  std::vector<FileUse> files;
  // No file written over a file read, or written twice: the output
  // policy (file_policy.h), in a scope of the pipeline's own nested in the
  // run's, so that the command's key file and outputs count too.
  void CheckAliasing() const
  {
    for (std::size_t i = 0; i < files.size(); ++i)
      for (std::size_t k = i + 1; k < files.size(); ++k)
        if (files[i].written && files[k].written && files[i].path == files[k].path)
          throw PipelineError(files[k].at + ": '" + files[k].param + "' " + files[k].path +
                              " is the file that " + files[i].at + " also writes ('" +
                              files[i].param + "'): refusing to overwrite it");
    RunFiles scope;
    try
    {
      for (const auto& f : files)
        if (!f.written && f.param == kKeyFileParam)
          DeclareKeyFile(f.path);
        else if (!f.written)
          DeclareInputFile(f.path, f.at + " '" + f.param + "'");
      for (const auto& f : files)
        if (f.written)
          CheckOutputFile(f.path, f.at + " '" + f.param + "'");
    }
    catch (const FilePolicyError& e)
    {
      throw PipelineError(e.what());
    }
  }
  void AddStage(const nlohmann::json& s,
    std::size_t index,
    const Variables& vars,
    std::string& previous);
  void Connect(Node& node, const std::vector<std::string>& inputs, const std::string& at);
  Node* Find(const std::string& id)
  {
    for (auto& n : nodes)
      if (n.id == id)
        return &n;
    return nullptr;
  }
};

namespace
{
void CheckPipelineShape(const nlohmann::json& d)
{
  if (!d.is_object() || !d.contains("stages") || !d["stages"].is_array())
    throw PipelineError("a pipeline is a JSON object with a \"stages\" array");
  for (auto it = d.begin(); it != d.end(); ++it)
    if (it.key() != "name" && it.key() != "stages" && it.key() != "description")
      throw PipelineError("unknown pipeline key '" + it.key() + "'");
  if (d.contains("name") && !d["name"].is_string())
    throw PipelineError("the pipeline's \"name\" must be a string");
  if (d["stages"].size() > kMaxStages)
    throw PipelineError("the pipeline has " + std::to_string(d["stages"].size()) +
                        " stages; at most " + std::to_string(kMaxStages) + " are accepted");
}

void CheckStageShape(const nlohmann::json& s, std::size_t index)
{
  if (!s.is_object())
    throw PipelineError("stage " + std::to_string(index) + " is not a JSON object");
  for (auto it = s.begin(); it != s.end(); ++it)
    if (it.key() != "id" && it.key() != "type" && it.key() != "input" && it.key() != "params" &&
        it.key() != "when" && it.key() != "options")
      throw PipelineError("stage " + std::to_string(index) + ": unknown key '" + it.key() + "'");
  if (!s.contains("type") || !s["type"].is_string())
    throw PipelineError("stage " + std::to_string(index) + " has no \"type\"");
}

// A stage's parameters: "params", then "options" (an object, or a variable
// that holds one as JSON text); a parameter given in both is an error.
std::map<std::string, std::string> GivenParams(const nlohmann::json& s,
  const StageEntry& st,
  const Variables& vars,
  const std::string& at)
{
  std::map<std::string, std::string> given;
  bool unset;
  auto take = [&](const nlohmann::json& obj, const std::string& from)
  {
    for (auto it = obj.begin(); it != obj.end(); ++it)
    {
      std::string value;
      if (it->is_string())
      {
        const ParamDescription* pd = st.description.FindParam(it.key());
        value = Substitute(it->get<std::string>(),
          vars,
          unset,
          at + " parameter '" + it.key() + "'",
          pd && pd->type == ParamType::Secret);
        if (unset)
          continue; // left at the stage's default (shipped pipelines rely on it)
      }
      else if (it->is_boolean())
        value = it->get<bool>() ? "true" : "false";
      else if (it->is_number_integer())
        value = it->dump();
      else if (it->is_number())
        value = NumberText(it->get<double>());
      else
        throw PipelineError(
          at + ": parameter '" + it.key() + "' must be a string, number or boolean");
      if (!given.emplace(it.key(), value).second)
        throw PipelineError(
          at + ": parameter '" + it.key() + "' is given twice (in " + from + " and before)");
    }
  };
  if (s.contains("params"))
  {
    if (!s["params"].is_object())
      throw PipelineError(at + ": \"params\" must be an object");
    take(s["params"], "\"params\"");
  }
  if (s.contains("options"))
  {
    nlohmann::json opts = s["options"];
    if (opts.is_string())
    {
      const std::string text = Substitute(opts.get<std::string>(), vars, unset, at + " options");
      if (unset || text.empty())
        opts = nlohmann::json::object();
      else
      {
        std::string why;
        opts = ParseJsonBounded(text, kMaxJsonDepth, &why);
        if (opts.is_discarded())
          throw PipelineError(at + ": \"options\" must hold a JSON object (" + why + ")");
      }
    }
    if (!opts.is_object())
      throw PipelineError(at + ": \"options\" must be a JSON object");
    take(opts, "\"options\"");
  }
  return given;
}

// An unreadable key file is bad input, said before anything runs; required
// parameters (a key, a payload, a record) must be given.
void CheckGivenParams(const StageEntry& st,
  const std::map<std::string, std::string>& given,
  const std::string& at)
{
  if (given.count(kKeyFileParam))
  {
    try
    {
      ReadKeyFile(given.at(kKeyFileParam));
    }
    catch (const InputError& e)
    {
      throw RunError(RunError::Input, at + ": " + e.what());
    }
  }
  for (const auto& d : st.description.params)
  {
    if (!d.required || given.count(d.name))
      continue;
    // A key may also come from a key file or MESHMARK_KEY.
    if (d.type == ParamType::Secret && (given.count(kKeyFileParam) || StageKeyAvailable("", "")))
      continue;
    throw PipelineError(
      at + ": parameter '" + d.name + "' is required (" + d.help + ")" +
      (d.type == ParamType::Secret ? ": give the key (meshmark run --key-file FILE sets ${key}), "
                                     "key_file, or MESHMARK_KEY"
                                   : ""));
  }
}

// A stage's inputs: "input": "id" or "id:port" (default: the previous
// stage), or a list for a stage with several inputs; their number checked
// against the stage's ports.
std::vector<std::string> StageInputs(const nlohmann::json& s,
  const StageEntry& st,
  const Variables& vars,
  const std::string& previous,
  const std::string& type,
  const std::string& at)
{
  const auto& ports = st.description.inputs;
  std::vector<std::string> inputs;
  bool unset;
  if (s.contains("input"))
  {
    const auto& in = s["input"];
    if (in.is_null())
      ;
    else if (in.is_string())
      inputs.push_back(Substitute(in.get<std::string>(), vars, unset, at));
    else if (in.is_array())
    {
      for (const auto& e : in)
      {
        if (!e.is_string())
          throw PipelineError(at + ": \"input\" must list stage ids");
        inputs.push_back(Substitute(e.get<std::string>(), vars, unset, at));
      }
    }
    else
      throw PipelineError(at + ": \"input\" must be a stage id or a list of them");
  }
  else if (!ports.empty() && !previous.empty())
    inputs.push_back(previous);
  if (ports.empty() && !inputs.empty())
    throw PipelineError(at + ": a " + type + " stage takes no input");
  std::size_t needed = 0;
  for (const auto& port : ports)
    needed += port.optional ? 0 : 1;
  if (inputs.size() < needed || inputs.size() > ports.size())
  {
    std::string names;
    for (const auto& port : ports)
      names += (names.empty() ? "" : ", ") + port.name + (port.optional ? " (optional)" : "");
    throw PipelineError(at + (inputs.empty() ? ": needs an input stage" : ": takes ") +
                        (inputs.empty() ? "" : std::to_string(ports.size()) + " input(s)") + " (" +
                        names + ")" + (needed > 1 ? ": give \"input\": [\"stage\", ...]" : ""));
  }
  return inputs;
}
} // namespace

// Stage `index` of the description (its id into `previous`), unless its
// "when" variable is unset.
void Pipeline::Impl::AddStage(const nlohmann::json& s,
  std::size_t index,
  const Variables& vars,
  std::string& previous)
{
  CheckStageShape(s, index);
  bool unset;
  const std::string where = "stage " + std::to_string(index);
  const std::string type = Substitute(s["type"].get<std::string>(), vars, unset, where);
  if (s.contains("id") && !s["id"].is_string())
    throw PipelineError(where + ": \"id\" must be a string");
  const std::string id = s.value("id", type + std::to_string(index));
  const std::string at = "stage '" + id + "' (" + type + ")";
  if (s.contains("when"))
  {
    if (!s["when"].is_string())
      throw PipelineError(at + ": \"when\" must name a variable");
    if (!vars.count(s["when"].get<std::string>()))
      return;
  }
  const StageEntry& st = detail::FindStageEntry(type, at);
  if (Find(id))
    throw PipelineError(at + ": duplicate stage id '" + id + "'");
  Node node;
  node.id = id;
  node.type = type;
  node.algo = st.make();
  node.failure = st.description.failure;
  node.errors = vtkSmartPointer<vtkMeshMarkErrorObserver>::New();
  node.errors->Watch(node.algo);
  node.timer = vtkSmartPointer<StageTimer>::New();
  node.algo->AddObserver(vtkCommand::StartEvent, node.timer);
  node.algo->AddObserver(vtkCommand::EndEvent, node.timer);

  const std::map<std::string, std::string> given = GivenParams(s, st, vars, at);
  for (const auto& kv : given)
    SetStageParam(st, node.algo, kv.first, kv.second, at);
  for (const auto& d : st.description.params)
    if (d.type == ParamType::File && given.count(d.name) && !given.at(d.name).empty())
      files.push_back({ at, d.name, given.at(d.name), d.written });
  CheckGivenParams(st, given, at);
  Connect(node, StageInputs(s, st, vars, previous, type, at), at);
  previous = id;
  nodes.push_back(std::move(node));
}

// The node's inputs, each "id" or "id:port" of an earlier stage.
void Pipeline::Impl::Connect(Node& node,
  const std::vector<std::string>& inputs,
  const std::string& at)
{
  for (std::size_t k = 0; k < inputs.size(); ++k)
  {
    const std::string& input = inputs[k];
    int port = 0;
    std::string srcId = input;
    const auto colon = input.rfind(':');
    if (colon != std::string::npos)
    {
      srcId = input.substr(0, colon);
      try
      {
        port = std::stoi(input.substr(colon + 1));
      }
      catch (...)
      {
        throw PipelineError(at + ": bad input port in '" + input + "'");
      }
    }
    Node* src = Find(srcId);
    if (!src)
      throw PipelineError(at + ": input '" + srcId + "' is not an earlier stage");
    if (port < 0 || port >= src->algo->GetNumberOfOutputPorts())
      throw PipelineError(
        at + ": stage '" + srcId + "' has no output port " + std::to_string(port));
    node.algo->SetInputConnection(static_cast<int>(k), src->algo->GetOutputPort(port));
    src->consumed = true;
  }
}

Pipeline::Pipeline(const nlohmann::json& d, const Variables& vars)
  : P(new Impl)
{
  CheckPipelineShape(d);
  P->name = d.value("name", std::string("pipeline"));
  std::string previous;
  std::size_t index = 0;
  for (const auto& s : d["stages"])
    P->AddStage(s, ++index, vars, previous);
  if (P->nodes.empty())
    throw PipelineError("the pipeline has no stages");
  P->CheckAliasing();
}

void Pipeline::SetParameter(const std::string& id,
  const std::string& name,
  const std::string& value)
{
  Impl::Node* n = P->Find(id);
  if (!n)
    throw PipelineError("no stage '" + id + "' in the pipeline");
  const std::string at = "stage '" + id + "' (" + n->type + ")";
  const StageEntry& st = detail::FindStageEntry(n->type, at);
  SetStageParam(st, n->algo, name, value, at);
  const ParamDescription* d = st.description.FindParam(name);
  if (d && d->type == ParamType::File)
  {
    auto& files = P->files;
    files.erase(std::remove_if(files.begin(),
                  files.end(),
                  [&](const Impl::FileUse& f) { return f.at == at && f.param == name; }),
      files.end());
    if (!value.empty())
      files.push_back({ at, name, value, d->written });
    P->CheckAliasing();
  }
}

Pipeline::~Pipeline() = default;
Pipeline::Pipeline(Pipeline&&) noexcept = default;

const std::string& Pipeline::Name() const
{
  return P->name;
}

vtkAlgorithm* Pipeline::Stage(const std::string& id) const
{
  auto* n = P->Find(id);
  return n ? n->algo.Get() : nullptr;
}

std::vector<std::string> Pipeline::StageIds() const
{
  std::vector<std::string> ids;
  for (const auto& n : P->nodes)
    ids.push_back(n.id);
  return ids;
}

const std::vector<std::string>& Pipeline::Warnings() const
{
  return P->warnings;
}

void Pipeline::ClearMessages()
{
  for (auto& n : P->nodes)
    n.errors->Clear();
  P->warnings.clear();
}

namespace
{
vtkIdType FirstNonFinitePoint(vtkPolyData* pd)
{
  vtkPoints* pts = pd->GetPoints();
  if (!pts)
    return -1;
  vtkDataArray* a = pts->GetData();
  const vtkIdType n = a->GetNumberOfValues();
  for (vtkIdType k = 0; k < n; ++k)
    if (!std::isfinite(a->GetComponent(k / 3, static_cast<int>(k % 3))))
      return k / 3;
  return -1;
}
} // namespace

std::vector<std::pair<std::string, double>> Pipeline::StageSeconds() const
{
  std::vector<std::pair<std::string, double>> r;
  for (const auto& n : P->nodes)
    r.emplace_back(n.id, n.timer->Seconds);
  return r;
}

void Pipeline::UpdateChecked(const std::string& id)
{
  Impl::Node* n = P->Find(id);
  if (!n)
    throw PipelineError("no stage '" + id + "' in the pipeline");
  n->algo->Update();
  for (const auto& b : P->nodes)
    if (b.errors->HasError())
    {
      // A method stage knows whether its key, record or output failed.
      RunError::Kind kind = b.failure;
      if (auto* m = vtkMeshMarkMethodFilter::SafeDownCast(b.algo))
        kind = m->GetFailureKind() == 3   ? RunError::Input
               : m->GetFailureKind() == 4 ? RunError::Output
                                          : kind;
      throw RunError(kind, b.errors->GetErrors().front());
    }
  // A non-finite point is a failed computation: never written.
  if (n->type != "write")
    for (int port = 0; port < n->algo->GetNumberOfOutputPorts(); ++port)
      if (auto* pd = vtkPolyData::SafeDownCast(n->algo->GetOutputDataObject(port)))
        if (const vtkIdType bad = FirstNonFinitePoint(pd); bad >= 0)
          throw RunError(RunError::Processing,
            "stage '" + n->id + "' (" + n->type + ") computed a non-finite coordinate at vertex " +
              std::to_string(bad) + ": nothing is written");
}

void Pipeline::Run(bool progress)
{
  for (auto& n : P->nodes)
  {
    n.timer->Seconds = 0;
    n.timer->Depth = 0;
  }
  std::vector<vtkSmartPointer<ProgressPrinter>> printers;
  if (progress)
  {
    const bool tty = isatty(fileno(stderr));
    for (auto& n : P->nodes)
    {
      auto pr = vtkSmartPointer<ProgressPrinter>::New();
      pr->Label = n.id;
      pr->Tty = tty;
      n.algo->AddObserver(vtkCommand::StartEvent, pr);
      n.algo->AddObserver(vtkCommand::ProgressEvent, pr);
      n.algo->AddObserver(vtkCommand::EndEvent, pr);
      printers.push_back(pr);
    }
  }
  // Everything but the writers first: a writer must not run (and leave a
  // file) when a stage before it failed.
  for (int writers = 0; writers < 2; ++writers)
    for (auto& n : P->nodes)
    {
      const bool isWriter = n.type == "write";
      if (isWriter != (writers == 1))
        continue;
      UpdateChecked(n.id);
    }
  // The writers' files were staged (an open OutputGroup): all in place now.
  try
  {
    CommitOpenOutputGroup();
  }
  catch (const OutputError& e)
  {
    throw RunError(RunError::Output, e.what());
  }
  P->warnings.clear();
  for (const auto& n : P->nodes)
    for (const auto& w : n.errors->GetWarnings())
      P->warnings.push_back(w);
  for (auto& n : P->nodes)
    for (auto& pr : printers)
      n.algo->RemoveObserver(pr);
}
} // namespace meshmark
