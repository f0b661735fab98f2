#include "lida/params.hpp"

#include <cmath>

#include "lida/format.hpp"

namespace lida {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "number";
    case ParamType::String: return "string";
    case ParamType::Choice: return "choice";
    case ParamType::DoubleList: return "list of numbers";
    case ParamType::StringList: return "list of strings";
    case ParamType::Yaml: return "structure";
  }
  return "?";
}

const char* to_string(TypeKind k) {
  switch (k) {
    case TypeKind::Module: return "module";
    case TypeKind::Task: return "task";
    case TypeKind::World: return "world";
    case TypeKind::Protocol: return "protocol";
    case TypeKind::Extension: return "extension";
  }
  return "?";
}

std::string ParamSpec::range_text() const {
  if (type == ParamType::Choice) {
    std::string s = "one of ";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s;
  }
  if (type != ParamType::Int && type != ParamType::Double && type != ParamType::DoubleList) return "";
  if (std::isinf(min) && std::isinf(max)) return "";
  return "[" + format_short(min) + ", " + format_short(max) + "]";
}

std::string ParamSpec::default_text() const {
  if (required()) return "(required)";
  return value_to_text(default_value);
}

const ParamSpec* Manifest::find_param(const std::string& name) const {
  for (const auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

ManifestBuilder::ManifestBuilder(std::string type, TypeKind kind, std::string doc) {
  m_.type = std::move(type);
  m_.kind = kind;
  m_.doc = std::move(doc);
}

namespace {
ParamSpec spec(std::string name, ParamType t, std::string doc, std::string unit = {}) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = t;
  s.doc = std::move(doc);
  s.unit = std::move(unit);
  return s;
}
}  // namespace

ManifestBuilder& ManifestBuilder::param_bool(std::string name, std::optional<bool> def, std::string doc) {
  auto s = spec(std::move(name), ParamType::Bool, std::move(doc));
  if (def) s.default_value = *def;
  m_.params.push_back(std::move(s));
  return *this;
}

ManifestBuilder& ManifestBuilder::param_int(std::string name, std::optional<std::int64_t> def,
                                            std::int64_t min, std::int64_t max, std::string doc,
                                            std::string unit) {
  auto s = spec(std::move(name), ParamType::Int, std::move(doc), std::move(unit));
  if (def) s.default_value = *def;
  s.min = static_cast<double>(min);
  s.max = static_cast<double>(max);
  m_.params.push_back(std::move(s));
  return *this;
}

ManifestBuilder& ManifestBuilder::param_double(std::string name, std::optional<double> def, double min,
                                               double max, std::string doc, std::string unit) {
  auto s = spec(std::move(name), ParamType::Double, std::move(doc), std::move(unit));
  if (def) s.default_value = *def;
  s.min = min;
  s.max = max;
  m_.params.push_back(std::move(s));
  return *this;
}

ManifestBuilder& ManifestBuilder::param_string(std::string name, std::optional<std::string> def,
                                               std::string doc) {
  auto s = spec(std::move(name), ParamType::String, std::move(doc));
  if (def) s.default_value = *def;
  m_.params.push_back(std::move(s));
  return *this;
}

ManifestBuilder& ManifestBuilder::param_choice(std::string name, std::optional<std::string> def,
                                               std::vector<std::string> choices, std::string doc) {
  auto s = spec(std::move(name), ParamType::Choice, std::move(doc));
  if (def) s.default_value = *def;
  s.choices = std::move(choices);
  m_.params.push_back(std::move(s));
  return *this;
}

ManifestBuilder& ManifestBuilder::param_doubles(std::string name, std::optional<std::vector<double>> def,
                                                double min, double max, std::string doc, std::string unit) {
  auto s = spec(std::move(name), ParamType::DoubleList, std::move(doc), std::move(unit));
  if (def) s.default_value = *def;
  s.min = min;
  s.max = max;
  m_.params.push_back(std::move(s));
  return *this;
}

ManifestBuilder& ManifestBuilder::param_strings(std::string name,
                                                std::optional<std::vector<std::string>> def,
                                                std::string doc) {
  auto s = spec(std::move(name), ParamType::StringList, std::move(doc));
  if (def) s.default_value = *def;
  m_.params.push_back(std::move(s));
  return *this;
}

ManifestBuilder& ManifestBuilder::param_yaml(std::string name, bool required, std::string doc) {
  auto s = spec(std::move(name), ParamType::Yaml, std::move(doc));
  if (!required) s.default_value = YAML::Node();
  m_.params.push_back(std::move(s));
  return *this;
}

ManifestBuilder& ManifestBuilder::connection(std::string name, std::string interface, bool required,
                                             bool multiple, std::string doc) {
  m_.connections.push_back(ConnectionSpec{std::move(name), std::move(interface), required, multiple, std::move(doc)});
  return *this;
}

ManifestBuilder& ManifestBuilder::provides(std::string interface) {
  m_.provides.push_back(std::move(interface));
  return *this;
}

ManifestBuilder& ManifestBuilder::module_interface(std::string interface) {
  m_.module_interface = std::move(interface);
  return *this;
}

Params::Params(const Manifest& manifest, SourceMark origin) : owner_type_(manifest.type), origin_(std::move(origin)) {
  for (const auto& p : manifest.params) order_.push_back(p.name);
}

const ParamValue& Params::at(const std::string& name, ParamType t) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    throw ConfigError(origin_.path + ": '" + owner_type_ + "' has no parameter '" + name + "'");
  }
  (void)t;
  return it->second;
}

bool Params::get_bool(const std::string& name) const { return std::get<bool>(at(name, ParamType::Bool)); }
std::int64_t Params::get_int(const std::string& name) const {
  return std::get<std::int64_t>(at(name, ParamType::Int));
}
double Params::get_double(const std::string& name) const {
  const auto& v = at(name, ParamType::Double);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}
const std::string& Params::get_string(const std::string& name) const {
  return std::get<std::string>(at(name, ParamType::String));
}
const std::vector<double>& Params::get_doubles(const std::string& name) const {
  return std::get<std::vector<double>>(at(name, ParamType::DoubleList));
}
const std::vector<std::string>& Params::get_strings(const std::string& name) const {
  return std::get<std::vector<std::string>>(at(name, ParamType::StringList));
}
YAML::Node Params::get_yaml(const std::string& name) const {
  return std::get<YAML::Node>(at(name, ParamType::Yaml));
}
bool Params::was_given(const std::string& name) const {
  auto it = given_.find(name);
  return it != given_.end() && it->second;
}

SourceMark Params::mark(const std::string& name) const {
  if (name.empty()) return origin_;
  auto it = marks_.find(name);
  if (it != marks_.end()) return it->second;
  SourceMark m = origin_;
  m.path += "." + name;
  return m;
}

Diagnostic Params::error(const std::string& name, const std::string& message) const {
  SourceMark m = mark(name);
  return Diagnostic{m.file, m.line, m.column, m.path, message};
}

Diagnostic Params::error_at(const YAML::Node& node, const std::string& path, const std::string& message) const {
  Diagnostic d{origin_.file, 0, 0, origin_.path + "." + path, message};
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
    const std::string& p = it->first;
    if (d.path == p || (d.path.size() > p.size() && d.path.compare(0, p.size(), p) == 0 &&
                        (d.path[p.size()] == '.' || d.path[p.size()] == '['))) {
      d.file = it->second;
      return d;
    }
  }
  if (node.IsDefined() && node.Mark().line >= 0) {
    d.line = node.Mark().line + 1;
    d.column = node.Mark().column + 1;
  }
  return d;
}

void Params::set(const std::string& name, ParamValue v, SourceMark m, bool given) {
  values_[name] = std::move(v);
  marks_[name] = std::move(m);
  given_[name] = given;
}

YAML::Node value_to_yaml(const ParamValue& v) {
  YAML::Node n;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          n = YAML::Node();
        } else if constexpr (std::is_same_v<T, YAML::Node>) {
          n = YAML::Clone(x);
        } else if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>>) {
          n = YAML::Node(YAML::NodeType::Sequence);
          for (const auto& e : x) n.push_back(e);
          n.SetStyle(YAML::EmitterStyle::Flow);
        } else {
          n = x;
        }
      },
      v);
  return n;
}

std::string value_to_text(const ParamValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "(required)";
  if (const auto* n = std::get_if<YAML::Node>(&v)) {
    if (!n->IsDefined() || n->IsNull()) return "(none)";
  }
  if (const auto* s = std::get_if<std::string>(&v)) return s->empty() ? "\"\"" : *s;
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const auto* d = std::get_if<double>(&v)) return format_short(*d);
  // As the doubles above (12 significant digits), not the emitter's 17: 0.1, not 0.10000000000000001.
  if (const auto* list = std::get_if<std::vector<double>>(&v)) {
    std::string s = "[";
    for (std::size_t i = 0; i < list->size(); ++i) s += (i ? ", " : "") + format_short((*list)[i]);
    return s + "]";
  }
  YAML::Emitter e;
  e << YAML::Flow << value_to_yaml(v);
  return e.c_str();
}

YAML::Node params_to_yaml(const Params& p) {
  YAML::Node n(YAML::NodeType::Map);
  for (const auto& name : p.order()) {
    auto it = p.values().find(name);
    if (it == p.values().end()) continue;
    if (const auto* y = std::get_if<YAML::Node>(&it->second); y && (!y->IsDefined() || y->IsNull())) continue;
    n[name] = value_to_yaml(it->second);
  }
  return n;
}

}  // namespace lida
