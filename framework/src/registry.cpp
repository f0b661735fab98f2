#include "lida/registry.hpp"

#include <algorithm>

#include "lida/config.hpp"
#include "lida/plugin.hpp"

namespace lida {

namespace {
std::string offered(const RegisteredType& t) {
  const std::string what = t.manifest.kind == TypeKind::Extension ? t.manifest.extension_interface : to_string(t.manifest.kind);
  return t.origin + ": offers " + what + " type '" + t.manifest.type + "', which is already registered by ";
}
}  // namespace

void Registry::add(RegisteredType t) {
  auto it = types_.find(t.manifest.type);
  if (it != types_.end()) throw PluginError(offered(t) + it->second.origin);
  const std::string name = t.manifest.type;
  types_.emplace(name, std::move(t));
}

void Registry::add_module(const Manifest& m, ModuleFactory f) {
  RegisteredType t;
  t.manifest = m;
  t.manifest.kind = TypeKind::Module;
  t.make_module = std::move(f);
  t.origin = origin_;
  t.library = library_;
  add(std::move(t));
}

void Registry::add_task(const Manifest& m, TaskFactory f) {
  RegisteredType t;
  t.manifest = m;
  t.manifest.kind = TypeKind::Task;
  t.make_task = std::move(f);
  t.origin = origin_;
  t.library = library_;
  add(std::move(t));
}

void Registry::add_world(const Manifest& m, WorldFactory f) {
  RegisteredType t;
  t.manifest = m;
  t.manifest.kind = TypeKind::World;
  t.make_world = std::move(f);
  t.origin = origin_;
  t.library = library_;
  add(std::move(t));
}

void Registry::add_protocol(const Manifest& m, ProtocolFactory f) {
  RegisteredType t;
  t.manifest = m;
  t.manifest.kind = TypeKind::Protocol;
  t.make_protocol = std::move(f);
  t.origin = origin_;
  t.library = library_;
  add(std::move(t));
}

void Registry::add_extension_type(const Manifest& m, const char* interface, std::any factory) {
  RegisteredType t;
  t.manifest = m;
  t.manifest.kind = TypeKind::Extension;
  t.manifest.extension_interface = interface;
  t.make_extension = std::move(factory);
  t.origin = origin_;
  t.library = library_;
  auto& of_interface = extensions_[interface];
  auto it = of_interface.find(m.type);
  if (it != of_interface.end()) throw PluginError(offered(t) + it->second.origin);
  of_interface.emplace(m.type, std::move(t));
}

const RegisteredType* Registry::find_extension(const std::string& interface, const std::string& name) const {
  auto i = extensions_.find(interface);
  if (i == extensions_.end()) return nullptr;
  auto it = i->second.find(name);
  return it == i->second.end() ? nullptr : &it->second;
}

std::vector<const RegisteredType*> Registry::extensions(const std::string& interface) const {
  std::vector<const RegisteredType*> out;
  auto i = extensions_.find(interface);
  if (i != extensions_.end())
    for (const auto& [name, t] : i->second) out.push_back(&t);
  return out;
}

std::vector<std::string> Registry::extension_interfaces() const {
  std::vector<std::string> out;
  for (const auto& [interface, types] : extensions_)
    if (!types.empty()) out.push_back(interface);
  return out;
}

Diagnostic Registry::located(const ExtensionRequest& request, const std::string& message) {
  return Diagnostic{request.where.file, request.where.line, request.where.column, request.where.path, message};
}

const RegisteredType* Registry::select_extension(const std::string& interface, const ExtensionRequest& request,
                                                 Diagnostics& diag) const {
  if (const RegisteredType* t = find_extension(interface, request.name)) return t;
  std::vector<std::string> names;
  for (const auto* t : extensions(interface)) names.push_back(t->manifest.type);
  std::string msg = "unknown " + interface + " type '" + request.name + "'";
  const std::string hint = did_you_mean(request.name, names);
  msg += hint.empty() ? " (run `lida list --kind " + interface + "` to see the registered types)" : " (" + hint + ")";
  diag.add(located(request, msg));
  return nullptr;
}

namespace {
bool in_range(const ParamSpec& spec, double v) { return v >= spec.min && v <= spec.max; }

// Whether an inherited value is one the parameter accepts.
bool fits(const ParamSpec& spec, const ParamValue& v) {
  switch (spec.type) {
    case ParamType::Bool: return std::holds_alternative<bool>(v);
    case ParamType::Int: {
      const auto* i = std::get_if<std::int64_t>(&v);
      return i != nullptr && in_range(spec, static_cast<double>(*i));
    }
    case ParamType::Double: {
      const auto* d = std::get_if<double>(&v);
      return d != nullptr && in_range(spec, *d);
    }
    case ParamType::String: return std::holds_alternative<std::string>(v);
    case ParamType::Choice: {
      const auto* s = std::get_if<std::string>(&v);
      return s != nullptr && std::find(spec.choices.begin(), spec.choices.end(), *s) != spec.choices.end();
    }
    case ParamType::DoubleList: {
      const auto* xs = std::get_if<std::vector<double>>(&v);
      return xs != nullptr && std::all_of(xs->begin(), xs->end(), [&](double x) { return in_range(spec, x); });
    }
    case ParamType::StringList: return std::holds_alternative<std::vector<std::string>>(v);
    case ParamType::Yaml: return std::holds_alternative<YAML::Node>(v);
  }
  return false;
}
}  // namespace

Params Registry::extension_params(const RegisteredType& t, const ExtensionRequest& request, Diagnostics& diag) const {
  // Parameters set by a --set override carry positions inside the override's text: dropped.
  const bool overridden = request.params_where.line == 0;
  const auto at = [&](const SourceMark& m) {
    return overridden ? SourceMark{request.params_where.file, 0, 0, m.path} : m;
  };
  Diagnostics found;
  Params out = validate_params(request.params, t.manifest, request.params_where.file, request.params_where.path, found);
  for (const Diagnostic& d : found.items())
    diag.add(overridden ? Diagnostic{d.file, 0, 0, d.path, d.message} : d);
  for (const auto& [name, v] : request.inherited) {
    const ParamSpec* spec = t.manifest.find_param(name);
    if (spec == nullptr) continue;
    if (out.was_given(name)) {
      const SourceMark m = at(out.mark(name));
      diag.add(Diagnostic{m.file, m.line, m.column, m.path,
                          "'" + t.manifest.type + "' takes '" + name + "' from " + v.mark.path + "; set it there"});
      continue;
    }
    if (!fits(*spec, v.value)) {
      std::string expected = to_string(spec->type);
      const std::string range = spec->range_text();
      if (!range.empty()) expected += " in " + range;
      diag.add(Diagnostic{v.mark.file, v.mark.line, v.mark.column, v.mark.path,
                          "'" + t.manifest.type + "' takes '" + name + "' as a " + expected + ", got " +
                              value_to_text(v.value)});
      continue;
    }
    out.set(name, v.value, v.mark, v.given);
  }
  return out;
}

void Registry::extension_type_mismatch(const RegisteredType& t, const ExtensionRequest& request, Diagnostics& diag) {
  diag.add(located(request, "'" + t.manifest.type + "' (" + t.origin + ") implements " + t.manifest.extension_interface +
                                " with another C++ type than this lida's; rebuild it against this lida"));
}

const RegisteredType* Registry::find(const std::string& type) const {
  auto it = types_.find(type);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<const RegisteredType*> Registry::of_kind(TypeKind k) const {
  std::vector<const RegisteredType*> out;
  if (k == TypeKind::Extension) {
    for (const auto& [interface, types] : extensions_)
      for (const auto& [name, t] : types) out.push_back(&t);
    return out;
  }
  for (const auto& [name, t] : types_)
    if (t.manifest.kind == k) out.push_back(&t);
  return out;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, t] : types_) out.push_back(name);
  return out;
}

void Registry::absorb(Registry& staged) {
  for (const auto& [name, t] : staged.types_) {
    auto it = types_.find(name);
    if (it != types_.end()) throw PluginError(offered(t) + it->second.origin);
  }
  for (const auto& [interface, types] : staged.extensions_)
    for (const auto& [name, t] : types)
      if (const RegisteredType* had = find_extension(interface, name)) throw PluginError(offered(t) + had->origin);
  for (auto& [name, t] : staged.types_) types_.emplace(name, std::move(t));
  staged.types_.clear();
  for (auto& [interface, types] : staged.extensions_)
    for (auto& [name, t] : types) extensions_[interface].emplace(name, std::move(t));
  staged.extensions_.clear();
  libraries_.insert(libraries_.end(), staged.libraries_.begin(), staged.libraries_.end());
  staged.libraries_.clear();
  handles_.insert(handles_.end(), staged.handles_.begin(), staged.handles_.end());
  staged.handles_.clear();
}

bool Registry::has_library(const std::string& path) const {
  for (const auto& l : libraries_)
    if (l == path) return true;
  return false;
}

void Registry::begin_origin(std::string origin, std::shared_ptr<PluginLibrary> lib) {
  origin_ = std::move(origin);
  library_ = std::move(lib);
  if (library_) {
    libraries_.push_back(library_->path());
    handles_.push_back(library_);
  }
}

void Registry::end_origin() {
  origin_ = "built-in";
  library_.reset();
}

}  // namespace lida
