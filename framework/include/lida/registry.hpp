#pragma once

#include <any>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lida/module.hpp"
#include "lida/params.hpp"
#include "lida/protocol.hpp"
#include "lida/task.hpp"
#include "lida/world.hpp"

namespace lida {

class PluginLibrary;

// What a task factory gets: the module the task belongs to and its validated parameters.
struct TaskArgs {
  Module& module;
  const Params& params;
  Diagnostics& diag;
};

using ModuleFactory = std::function<std::unique_ptr<Module>()>;
using TaskFactory = std::function<std::unique_ptr<Task>(const TaskArgs&)>;
using WorldFactory = std::function<std::unique_ptr<World>()>;
using ProtocolFactory = std::function<std::unique_ptr<Protocol>()>;

// What an extension factory gets: the extension's validated parameters.
struct ExtensionArgs {
  const Params& params;
  Diagnostics& diag;
};
template <class I>
using ExtensionFactory = std::function<std::unique_ptr<I>(const ExtensionArgs&)>;

// An object made from an extension type, with the library it came from: the library stays
// loaded while the object lives (it is declared first, so it goes last).
template <class I>
struct Extension {
  std::shared_ptr<PluginLibrary> library;
  std::unique_ptr<I> object;

  explicit operator bool() const { return object != nullptr; }
  I* get() const { return object.get(); }
  I* operator->() const { return object.get(); }
  I& operator*() const { return *object; }
};

// A value given elsewhere for a parameter an extension may declare (e.g. a module's own key).
struct InheritedValue {
  ParamValue value;
  SourceMark mark;
  bool given = false;
};

// Where an agent file selects an extension: its name, where the name was given, and its
// parameters (a map, or null for all defaults).
struct ExtensionRequest {
  std::string name;
  SourceMark where;
  YAML::Node params;
  SourceMark params_where;  // the file and key path of `params`, for error messages
  // Values for parameters the extension declares, taken instead of `params` (which must not
  // give them too); names it does not declare are ignored.
  std::map<std::string, InheritedValue> inherited;
};

// A registered type with the library it came from ("built-in" or a plugin path).
struct RegisteredType {
  Manifest manifest;
  ModuleFactory make_module;
  TaskFactory make_task;
  WorldFactory make_world;
  ProtocolFactory make_protocol;
  std::any make_extension;  // an ExtensionFactory<I> of the interface manifest.extension_interface
  std::string origin;
  std::shared_ptr<PluginLibrary> library;  // keeps a plugin loaded while its objects live
};

// The types an agent can be built from. Built-in modules and plugins register through the
// same entry point (see plugin.hpp).
class Registry {
 public:
  void add_module(const Manifest& m, ModuleFactory f);
  void add_task(const Manifest& m, TaskFactory f);
  void add_world(const Manifest& m, WorldFactory f);
  void add_protocol(const Manifest& m, ProtocolFactory f);

  // Extensions: types of an interface that a layer above the kernel defines, e.g. the η
  // policies of the sensory-motor systems. `I` names its interface in a static member
  //   static constexpr const char* kExtensionInterface = "lida.eta_policy";
  // Names are unique within an interface; `lida list` shows each interface as a kind.
  template <class I>
  void add_extension(const Manifest& m, ExtensionFactory<I> f) {
    add_extension_type(m, I::kExtensionInterface, std::any(std::move(f)));
  }
  // The extension `name` of interface `I`, or nullptr.
  template <class I>
  const RegisteredType* find_extension(const std::string& name) const {
    return find_extension(I::kExtensionInterface, name);
  }
  // Makes the extension a request names, its parameters validated against its manifest.
  // An unknown name is reported at request.where as an unknown module type is (with "did you
  // mean"), parameter problems at their keys, and what the factory throws at request.where;
  // the result is then empty and `diag` says why.
  template <class I>
  Extension<I> make_extension(const ExtensionRequest& request, Diagnostics& diag) const {
    Extension<I> out;
    const RegisteredType* t = select_extension(I::kExtensionInterface, request, diag);
    if (t == nullptr) return out;
    const auto* factory = std::any_cast<ExtensionFactory<I>>(&t->make_extension);
    if (factory == nullptr) {
      extension_type_mismatch(*t, request, diag);
      return out;
    }
    const std::size_t errors = diag.size();
    const Params params = extension_params(*t, request, diag);
    if (diag.size() != errors) return out;
    out.object = call_factory(request, diag, [&] { return (*factory)(ExtensionArgs{params, diag}); });
    if (out.object) out.library = t->library;
    return out;
  }

  const RegisteredType* find(const std::string& type) const;
  const RegisteredType* find_extension(const std::string& interface, const std::string& name) const;
  // Types of one kind, sorted by name (extensions: by interface, then name).
  std::vector<const RegisteredType*> of_kind(TypeKind k) const;
  // Extension types of one interface, sorted by name; the interfaces that have any.
  std::vector<const RegisteredType*> extensions(const std::string& interface) const;
  std::vector<std::string> extension_interfaces() const;
  std::vector<std::string> names() const;

  // Set by the plugin loader while a library registers, to attribute and protect its types.
  void begin_origin(std::string origin, std::shared_ptr<PluginLibrary> lib);
  void end_origin();
  // Moves every type of `staged` in, or none of them: a name registered twice throws
  // PluginError naming both origins.
  void absorb(Registry& staged);
  bool has_library(const std::string& path) const;
  const std::vector<std::string>& loaded_libraries() const { return libraries_; }

 private:
  void add(RegisteredType t);
  void add_extension_type(const Manifest& m, const char* interface, std::any factory);
  const RegisteredType* select_extension(const std::string& interface, const ExtensionRequest& request,
                                         Diagnostics& diag) const;
  Params extension_params(const RegisteredType& t, const ExtensionRequest& request, Diagnostics& diag) const;
  static void extension_type_mismatch(const RegisteredType& t, const ExtensionRequest& request, Diagnostics& diag);
  // Runs `make`, turning what it throws into a diagnostic at request.where.
  template <class F>
  static auto call_factory(const ExtensionRequest& request, Diagnostics& diag, F&& make) -> decltype(make()) {
    try {
      return make();
    } catch (const ConfigError& e) {
      for (const auto& d : e.diagnostics()) diag.add(d.file.empty() ? located(request, d.message) : d);
    } catch (const std::exception& e) {
      diag.add(located(request, e.what()));
    }
    return nullptr;
  }
  static Diagnostic located(const ExtensionRequest& request, const std::string& message);
  // Declared before types_ so that libraries are unloaded only after every factory is gone.
  std::vector<std::shared_ptr<PluginLibrary>> handles_;
  std::map<std::string, RegisteredType> types_;
  // interface → name → type
  std::map<std::string, std::map<std::string, RegisteredType>> extensions_;
  std::string origin_ = "built-in";
  std::shared_ptr<PluginLibrary> library_;
  std::vector<std::string> libraries_;
};

// Registers the framework's own and the standard modules (those built into this binary).
void register_builtins(Registry& registry);

}  // namespace lida
