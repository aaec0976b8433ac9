// SPDX-License-Identifier: GPL-3.0-or-later
// How a stage's parameters reach its VTK class (not installed): each
// parameter bound to its property's setter and getter by name (MM_BIND),
// so that a description and the property it sets cannot drift apart; and
// the stages each folder of filters describes (filters/<folder>/
// <folder>_stages.cpp, compiled into the pipelines library: its
// stage_folders::<folder>() is called for every folder of
// MESHMARK_STAGE_FOLDERS, pipelines/CMakeLists.txt).
#pragma once

#include "description/param_description.h"
#include "stage_registry.h"
#include "vtkAlgorithm.h"
#include "vtkMeshMarkEmbedFilter.h"
#include "vtkMeshMarkExtractFilter.h"
#include "vtkSmartPointer.h"

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace meshmark
{
namespace detail
{
// Setters and getters from member pointers, by the property's C++ type.
template<class B>
Setter SetterOf(void (B::*f)(bool))
{
  return [f](vtkAlgorithm* a, const ParamDescription&, const std::string& v)
  { (static_cast<B*>(a)->*f)(ParseBoolean(v)); };
}
template<class B>
Setter SetterOf(void (B::*f)(int))
{
  return [f](vtkAlgorithm* a, const ParamDescription& d, const std::string& v)
  {
    (static_cast<B*>(a)->*f)(
      d.type == ParamType::Choice ? d.ChoiceIndex(v) : static_cast<int>(ParseInteger(v)));
  };
}
template<class B>
Setter SetterOf(void (B::*f)(double))
{
  return [f](vtkAlgorithm* a, const ParamDescription&, const std::string& v)
  { (static_cast<B*>(a)->*f)(ParseNumber(v)); };
}
template<class B>
Setter SetterOf(void (B::*f)(long long))
{
  return [f](vtkAlgorithm* a, const ParamDescription&, const std::string& v)
  { (static_cast<B*>(a)->*f)(ParseInteger(v)); };
}
template<class B>
Setter SetterOf(void (B::*f)(const char*))
{
  return [f](vtkAlgorithm* a, const ParamDescription&, const std::string& v)
  { (static_cast<B*>(a)->*f)(v.c_str()); };
}
template<class B>
Setter SetterOf(void (B::*f)(const std::string&))
{
  return [f](vtkAlgorithm* a, const ParamDescription&, const std::string& v)
  { (static_cast<B*>(a)->*f)(v); };
}

template<class B>
Getter GetterOf(bool (B::*f)())
{
  return [f](vtkAlgorithm* a, const ParamDescription&)
  { return std::string((static_cast<B*>(a)->*f)() ? "true" : "false"); };
}
template<class B>
Getter GetterOf(int (B::*f)())
{
  return [f](vtkAlgorithm* a, const ParamDescription& d)
  {
    const int v = (static_cast<B*>(a)->*f)();
    if (d.type == ParamType::Choice)
      return v >= 0 && static_cast<std::size_t>(v) < d.choices.size()
               ? d.choices[static_cast<std::size_t>(v)]
               : std::to_string(v);
    return std::to_string(v);
  };
}
template<class B>
Getter GetterOf(double (B::*f)())
{
  return [f](vtkAlgorithm* a, const ParamDescription&)
  { return NumberText((static_cast<B*>(a)->*f)()); };
}
template<class B>
Getter GetterOf(long long (B::*f)())
{
  return [f](vtkAlgorithm* a, const ParamDescription&)
  { return std::to_string((static_cast<B*>(a)->*f)()); };
}
template<class B>
Getter GetterOf(const char* (B::*f)())
{
  return [f](vtkAlgorithm* a, const ParamDescription&)
  {
    const char* s = (static_cast<B*>(a)->*f)();
    return std::string(s ? s : "");
  };
}
template<class B>
Getter GetterOf(char* (B::*f)())
{
  return [f](vtkAlgorithm* a, const ParamDescription&)
  {
    const char* s = (static_cast<B*>(a)->*f)();
    return std::string(s ? s : "");
  };
}

// Property name and accessors from one token, so that they cannot disagree.
#define MM_BIND(Class, Prop)                                                                       \
  {                                                                                                \
#Prop, Binding                                                                                 \
    {                                                                                              \
      SetterOf(&Class::Set##Prop), GetterOf(&Class::Get##Prop)                                     \
    }                                                                                              \
  }
#define MM_BIND_SECRET(Class, Prop)                                                                \
  {                                                                                                \
#Prop, Binding                                                                                 \
    {                                                                                              \
      SetterOf(&Class::Set##Prop), nullptr                                                         \
    }                                                                                              \
  }

using Bindings = std::map<std::string, Binding>; // by property

/// The embedding's and the extraction's common properties (every method
/// filter has them, from vtkMeshMarkEmbedFilter and vtkMeshMarkExtractFilter).
Bindings EmbedCommon();
Bindings ExtractCommon();
/// a's bindings and b's.
Bindings With(Bindings a, const Bindings& b);

/// Whether a class has a Variant property (SetVariant(int)): one class for
/// several methods (cho-mean and cho-var), told apart by it.
template<class T, class = void>
struct HasVariant : std::false_type
{
};
template<class T>
struct HasVariant<T, std::void_t<decltype(std::declval<T&>().SetVariant(0))>> : std::true_type
{
};

/// A method's filter class: how to make it for a variant, its properties.
struct MethodClass
{
  std::function<vtkSmartPointer<vtkAlgorithm>(int variant)> make;
  Bindings props;
  bool has_variant = false; // the stage sets Variant to the description's
};

template<class T>
MethodClass Method(Bindings props)
{
  return { [](int variant)
    {
      auto f = vtkSmartPointer<T>::New();
      if constexpr (HasVariant<T>::value)
        f->SetVariant(variant);
      else
        (void)variant;
      return vtkSmartPointer<vtkAlgorithm>(f);
    },
    std::move(props),
    HasVariant<T>::value };
}

/// The method classes, by the names the methods' descriptions give them.
using MethodClasses = std::map<std::string, MethodClass>;

/// What one folder of filters contributes to the registry: the method
/// classes its methods' descriptions name (their embed and extract stages
/// come from the descriptions) and its other stages, in order.
struct StageFolder
{
  MethodClasses classes;
  std::vector<StageEntry> stages;
  /// A stage from its description, each parameter bound through `props`
  /// (a parameter whose property has no binding is a logic_error).
  void Add(StageDescription d,
    std::function<vtkSmartPointer<vtkAlgorithm>()> make,
    const Bindings& props);
};
/// The folders' functions, in the order of MESHMARK_STAGE_FOLDERS
/// (generated: stage_folders::<folder>() from filters/<folder>/<folder>_stages.cpp).
using StageFolderFunction = void (*)(StageFolder&);
std::vector<StageFolderFunction> StageFolderFunctions();

// Helpers of the folders' descriptions.
template<class T>
std::function<vtkSmartPointer<vtkAlgorithm>()> Factory()
{
  return [] { return vtkSmartPointer<T>::New(); };
}
PortDescription Port(const char* name, const char* help, bool optional = false);
/// A stage of one mesh in, one mesh out, labelled "MeshMark <label>".
StageDescription Stage(const char* type,
  const char* vtk_class,
  const char* label,
  const char* help,
  std::vector<ParamDescription> params = {});
/// The parameter, marked as a file the stage writes.
ParamDescription WrittenFile(ParamDescription p);
} // namespace detail
} // namespace meshmark
