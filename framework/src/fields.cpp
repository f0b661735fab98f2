#include "lida/fields.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "lida/format.hpp"
#include "lida/messages.hpp"

namespace lida {

Fields::Fields(const Params& params, const YAML::Node& node, std::string path, Diagnostics& diag)
    : params_(params), node_(node), path_(std::move(path)), diag_(diag) {
  if (!node.IsMap()) {
    ok_ = false;
    error(node, path_, "expected a map, got " + describe_node(node));
  }
}

void Fields::error(const YAML::Node& at, const std::string& path, const std::string& message) {
  const std::string& base = params_.origin().path;
  std::string rel = path;
  if (!base.empty() && rel.compare(0, base.size() + 1, base + ".") == 0) rel = rel.substr(base.size() + 1);
  diag_.add(params_.error_at(at, rel, message));
}

bool Fields::has(const std::string& key) const { return ok_ && node_[key].IsDefined(); }

YAML::Node Fields::get(const std::string& key, bool required) {
  known_.push_back(key);
  if (!ok_) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node v = node_[key];
  if (!v.IsDefined() && required) error(node_, path_, "missing required key '" + key + "'");
  return v;
}

std::string Fields::string(const std::string& key, std::optional<std::string> def) {
  YAML::Node v = get(key, !def.has_value());
  if (!v.IsDefined()) return def.value_or(std::string());
  if (!v.IsScalar()) {
    error(v, child(key), "expected a string, got " + describe_node(v));
    return def.value_or(std::string());
  }
  return v.Scalar();
}

double Fields::number(const std::string& key, std::optional<double> def, double min, double max) {
  YAML::Node v = get(key, !def.has_value());
  if (!v.IsDefined()) return def.value_or(0.0);
  double d = 0.0;
  char* end = nullptr;
  const bool parsed = v.IsScalar() && !v.Scalar().empty() &&
                      ((d = std::strtod(v.Scalar().c_str(), &end)), end == v.Scalar().c_str() + v.Scalar().size()) &&
                      std::isfinite(d);
  const std::string range = "[" + format_short(min) + ", " + format_short(max) + "]";
  if (!parsed) {
    error(v, child(key), "expected a number in " + range + ", got " + describe_node(v));
    return def.value_or(0.0);
  }
  if (d < min || d > max) {
    error(v, child(key), "expected a number in " + range + ", got " + format_short(d));
    return def.value_or(min);
  }
  return d;
}

std::int64_t Fields::integer(const std::string& key, std::optional<std::int64_t> def, std::int64_t min,
                             std::int64_t max) {
  YAML::Node v = get(key, !def.has_value());
  if (!v.IsDefined()) return def.value_or(0);
  std::int64_t i = 0;
  const std::string s = v.IsScalar() ? v.Scalar() : std::string();
  auto r = std::from_chars(s.data(), s.data() + s.size(), i);
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    error(v, child(key), "expected an integer in " + range + ", got " + describe_node(v));
    return def.value_or(min);
  }
  if (i < min || i > max) {
    error(v, child(key), "expected an integer in " + range + ", got " + std::to_string(i));
    return def.value_or(min);
  }
  return i;
}

bool Fields::boolean(const std::string& key, std::optional<bool> def) {
  YAML::Node v = get(key, !def.has_value());
  if (!v.IsDefined()) return def.value_or(false);
  if (v.IsScalar() && (v.Scalar() == "true" || v.Scalar() == "false")) return v.Scalar() == "true";
  error(v, child(key), "expected true or false, got " + describe_node(v));
  return def.value_or(false);
}

std::vector<std::string> Fields::strings(const std::string& key, std::optional<std::vector<std::string>> def) {
  YAML::Node v = get(key, !def.has_value());
  if (!v.IsDefined()) return def.value_or(std::vector<std::string>{});
  std::vector<std::string> out;
  if (v.IsScalar()) return {v.Scalar()};
  if (!v.IsSequence()) {
    error(v, child(key), "expected a list of strings, got " + describe_node(v));
    return def.value_or(std::vector<std::string>{});
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].IsScalar()) {
      error(v[i], child(key) + "[" + std::to_string(i) + "]", "expected a string, got " + describe_node(v[i]));
      continue;
    }
    out.push_back(v[i].Scalar());
  }
  return out;
}

std::vector<double> Fields::numbers(const std::string& key, std::optional<std::vector<double>> def, double min,
                                    double max, std::size_t count) {
  YAML::Node v = get(key, !def.has_value());
  if (!v.IsDefined()) return def.value_or(std::vector<double>{});
  const std::string range = "[" + format_short(min) + ", " + format_short(max) + "]";
  const std::string what = count > 0 ? "a list of " + std::to_string(count) + " numbers" : "a list of numbers";
  if (!v.IsSequence() || (count > 0 && v.size() != count)) {
    error(v, child(key),
          "expected " + what + " in " + range + ", got " +
              (v.IsSequence() ? std::to_string(v.size()) + " entries" : describe_node(v)));
    return def.value_or(std::vector<double>{});
  }
  std::vector<double> out;
  bool ok = true;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const YAML::Node e = v[i];
    const std::string at = child(key) + "[" + std::to_string(i) + "]";
    double d = 0.0;
    char* end = nullptr;
    const bool parsed = e.IsScalar() && !e.Scalar().empty() &&
                        ((d = std::strtod(e.Scalar().c_str(), &end)), end == e.Scalar().c_str() + e.Scalar().size()) &&
                        std::isfinite(d);
    if (!parsed) {
      error(e, at, "expected a number in " + range + ", got " + describe_node(e));
      ok = false;
    } else if (d < min || d > max) {
      error(e, at, "expected a number in " + range + ", got " + format_short(d));
      ok = false;
    }
    out.push_back(d);
  }
  return ok ? out : def.value_or(std::vector<double>{});
}

YAML::Node Fields::node(const std::string& key) { return get(key, false); }

void Fields::finish() {
  if (!ok_) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    error(it->first, child(key), unknown_key_message(key, known_));
  }
}

bool expect_list(const Params& params, const std::string& name, Diagnostics& diag, bool allow_absent) {
  YAML::Node n = params.get_yaml(name);
  if ((!n.IsDefined() || n.IsNull()) && allow_absent) return false;
  if (!n.IsSequence()) {
    diag.add(params.error(name, std::string("expected a list, got ") + describe_node(n)));
    return false;
  }
  return true;
}

}  // namespace lida
