#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "lida/error.hpp"

namespace lida {

enum class ParamType { Bool, Int, Double, String, Choice, DoubleList, StringList, Yaml };
const char* to_string(ParamType t);

using ParamValue =
    std::variant<std::monostate, bool, std::int64_t, double, std::string, std::vector<double>,
                 std::vector<std::string>, YAML::Node>;

// One declared parameter of a module, task, codelet or world type.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  ParamValue default_value;  // monostate: required
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // for Choice
  std::string doc;
  std::string unit;

  bool required() const { return std::holds_alternative<std::monostate>(default_value); }
  std::string range_text() const;
  std::string default_text() const;
};

// A typed, named connection a module needs to another module (the role of the Java
// framework's listeners and associated modules). `interface` names what the other module
// must provide (see Manifest::provides).
struct ConnectionSpec {
  std::string name;
  std::string interface;
  bool required = true;
  bool multiple = false;  // a list of modules, e.g. broadcast listeners
  std::string doc;
};

// Extension: a type of an interface a layer above the kernel defines (Registry::add_extension).
enum class TypeKind { Module, Task, World, Protocol, Extension };
const char* to_string(TypeKind k);

// What a type declares about itself: drives validation, `lida list` and the docs.
struct Manifest {
  std::string type;  // e.g. "lida.global_workspace"
  TypeKind kind = TypeKind::Module;
  std::string doc;
  std::vector<ParamSpec> params;
  std::vector<ConnectionSpec> connections;  // modules only
  std::vector<std::string> provides;        // interfaces a module offers to connections
  std::string module_interface;             // tasks: interface their module must provide ("" = any)
  std::string extension_interface;          // extensions: the interface they implement

  const ParamSpec* find_param(const std::string& name) const;
};

// Fluent construction of manifests in registration code.
class ManifestBuilder {
 public:
  ManifestBuilder(std::string type, TypeKind kind, std::string doc);
  ManifestBuilder& param_bool(std::string name, std::optional<bool> def, std::string doc);
  ManifestBuilder& param_int(std::string name, std::optional<std::int64_t> def, std::int64_t min,
                             std::int64_t max, std::string doc, std::string unit = {});
  ManifestBuilder& param_double(std::string name, std::optional<double> def, double min,
                                double max, std::string doc, std::string unit = {});
  ManifestBuilder& param_string(std::string name, std::optional<std::string> def, std::string doc);
  ManifestBuilder& param_choice(std::string name, std::optional<std::string> def,
                                std::vector<std::string> choices, std::string doc);
  ManifestBuilder& param_doubles(std::string name, std::optional<std::vector<double>> def,
                                 double min, double max, std::string doc, std::string unit = {});
  ManifestBuilder& param_strings(std::string name, std::optional<std::vector<std::string>> def,
                                 std::string doc);
  // Structured content (lists of maps, ...) that the type validates itself in configure().
  ManifestBuilder& param_yaml(std::string name, bool required, std::string doc);
  ManifestBuilder& connection(std::string name, std::string interface, bool required,
                              bool multiple, std::string doc);
  ManifestBuilder& provides(std::string interface);
  ManifestBuilder& module_interface(std::string interface);
  Manifest build() const { return m_; }
  operator Manifest() const { return m_; }

 private:
  Manifest m_;
};

// Where a value came from, so that a type's own checks can point at it.
struct SourceMark {
  std::string file;
  int line = 0;
  int column = 0;
  std::string path;
};

// Validated parameter values of one instance. Every declared parameter has a value
// (given or default) once validation has passed.
class Params {
 public:
  Params() = default;
  // Keeps the type name and the declared order of the parameters, not a pointer to the
  // manifest: a Params may outlive the registry it was validated against.
  Params(const Manifest& manifest, SourceMark origin);

  bool get_bool(const std::string& name) const;
  std::int64_t get_int(const std::string& name) const;
  double get_double(const std::string& name) const;
  const std::string& get_string(const std::string& name) const;
  const std::vector<double>& get_doubles(const std::string& name) const;
  const std::vector<std::string>& get_strings(const std::string& name) const;
  // Structured parameter; a null node when it was optional and not given.
  YAML::Node get_yaml(const std::string& name) const;
  bool was_given(const std::string& name) const;

  // Location of a parameter (or of the params block when name is empty).
  SourceMark mark(const std::string& name = {}) const;
  // A diagnostic pointing at a parameter, or at a position inside a structured one.
  Diagnostic error(const std::string& name, const std::string& message) const;
  Diagnostic error_at(const YAML::Node& node, const std::string& path, const std::string& message) const;

  void set(const std::string& name, ParamValue v, SourceMark m, bool given);
  // The overrides (canonical key path → name, e.g. "--set[0] k=v") that set values inside
  // these parameters, in the order applied: error_at names the last that set a node's path
  // instead of a position, which for a node an override made would be inside its text.
  void set_overrides(std::vector<std::pair<std::string, std::string>> overrides) { overrides_ = std::move(overrides); }
  const std::map<std::string, ParamValue>& values() const { return values_; }
  const std::string& owner_type() const { return owner_type_; }
  // Parameter names in the order the manifest declares them.
  const std::vector<std::string>& order() const { return order_; }
  const SourceMark& origin() const { return origin_; }

 private:
  const ParamValue& at(const std::string& name, ParamType t) const;
  std::string owner_type_;
  std::vector<std::string> order_;
  SourceMark origin_;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, SourceMark> marks_;
  std::map<std::string, bool> given_;
  std::vector<std::pair<std::string, std::string>> overrides_;
};

// Text form of a value as it appears in YAML (for --print-config, `lida list`).
std::string value_to_text(const ParamValue& v);
YAML::Node value_to_yaml(const ParamValue& v);
// The values as a YAML map in declaration order, leaving out the YAML values that are null or
// not given (the record of an effective configuration).
YAML::Node params_to_yaml(const Params& p);

}  // namespace lida
