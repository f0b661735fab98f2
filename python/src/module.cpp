// The extension module `lida._lida`: the exceptions, the registry and the bindings of the
// agent and of the experiment and sweep runs. The package's own layer (lida/__init__.py) wraps
// what this returns into pandas DataFrames and result objects.

#include <string>

#include <pybind11/stl.h>

#include <lida/error.hpp>
#include <lida/plugin.hpp>
#include <lida/version.hpp>

#include "binding.hpp"

namespace lida::python {
namespace {

// The command's text of a configuration error without its "lida: " prefix.
std::string config_error_text(const ConfigError& e) {
  std::string out = e.diagnostics().size() > 1 ? "configuration errors:" : "configuration error:";
  for (const auto& d : e.diagnostics()) out += "\n  " + d.format();
  return out;
}

void raise_config_error(const ConfigError& e) {
  py::list errors;
  py::list diagnostics;
  for (const auto& d : e.diagnostics()) {
    errors.append(d.format());
    py::dict item;
    item["file"] = d.file;
    item["line"] = d.line;
    item["column"] = d.column;
    item["path"] = d.path;
    item["message"] = d.message;
    diagnostics.append(item);
  }
  py::object cls = py::module_::import("lida._errors").attr("ConfigError");
  py::object error = cls(config_error_text(e), errors, diagnostics);
  PyErr_SetObject(cls.ptr(), error.ptr());
}

void raise_runtime_failure(const std::string& what) {
  py::object cls = py::module_::import("lida._errors").attr("RuntimeFailure");
  py::object error = cls(what);
  PyErr_SetObject(cls.ptr(), error.ptr());
}

py::dict manifest_dict(const RegisteredType& t) {
  const Manifest& m = t.manifest;
  py::dict out;
  out["type"] = m.type;
  out["kind"] = m.kind == TypeKind::Extension ? m.extension_interface : std::string(to_string(m.kind));
  out["doc"] = m.doc;
  out["origin"] = t.origin;
  out["provides"] = m.provides;
  out["runs_on"] = m.module_interface;
  py::list params;
  for (const auto& p : m.params) {
    py::dict d;
    d["name"] = p.name;
    d["type"] = to_string(p.type);
    d["default"] = p.default_text();
    d["required"] = p.required();
    d["range"] = p.range_text();
    d["unit"] = p.unit;
    d["doc"] = p.doc;
    params.append(d);
  }
  out["params"] = params;
  py::list connections;
  for (const auto& c : m.connections) {
    py::dict d;
    d["name"] = c.name;
    d["interface"] = c.interface;
    d["required"] = c.required;
    d["multiple"] = c.multiple;
    d["doc"] = c.doc;
    connections.append(d);
  }
  out["connections"] = connections;
  return out;
}

// The data of `lida list`: the kernel's kinds, then every extension interface, as it groups them.
py::list registry_types(const std::vector<std::string>& plugins) {
  Registry registry = make_registry();
  for (const auto& p : plugins) load_plugin(registry, resolve_plugin(p, "."));
  py::list out;
  for (TypeKind k : {TypeKind::Module, TypeKind::Task, TypeKind::World, TypeKind::Protocol})
    for (const RegisteredType* t : registry.of_kind(k)) out.append(manifest_dict(*t));
  for (const auto& interface : registry.extension_interfaces())
    for (const RegisteredType* t : registry.extensions(interface)) out.append(manifest_dict(*t));
  return out;
}

}  // namespace
}  // namespace lida::python

PYBIND11_MODULE(_lida, m) {
  namespace py = pybind11;
  using namespace lida::python;
  m.doc() = "The compiled core of the lida package; use the package `lida`, not this module.";
  m.attr("__version__") = lida::kVersion;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const lida::ConfigError& e) {
      raise_config_error(e);
    } catch (const std::exception& e) {
      raise_runtime_failure(e.what());
    }
  });
  m.def("registry", &registry_types, py::arg("plugins") = std::vector<std::string>{},
        "Every registered type with its manifest, as dicts (see lida.registry).");
  bind_agent(m);
  bind_runs(m);
}
