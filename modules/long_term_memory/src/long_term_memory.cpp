#include "lida/long_term_memory/long_term_memory.hpp"

#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <lida/plugin.hpp>

namespace lida::ltm {

namespace {

// Names appear in logs, traces and `--set` paths, so they are kept to identifier characters.
bool valid_name(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}

bool read_number(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return std::isfinite(out);
}

}  // namespace

Manifest LongTermMemoryModule::manifest() {
  return ManifestBuilder("lida.long_term_memory", TypeKind::Module,
                         "Named numbers that persist across trials; clear() restores the initial values.")
      .param_yaml("variables", false,
                  "map of variable name to initial number, e.g. {n: 0, s: 0, c: 0}; set() of another name creates it")
      .provides(LongTermMemory::kInterface)
      .build();
}

void LongTermMemoryModule::configure(const Params& p, Diagnostics& diag) {
  declared_.clear();
  initial_.clear();
  const YAML::Node vars = p.get_yaml("variables");
  if (vars && !vars.IsNull()) {
    if (!vars.IsMap()) {
      diag.add(p.error_at(vars, "variables", "expected a map of variable name to number, e.g. {n: 0, s: 0}"));
    } else {
      for (auto it = vars.begin(); it != vars.end(); ++it) {
        const std::string name = it->first.Scalar();
        const std::string path = "variables." + name;
        if (!valid_name(name)) {
          diag.add(p.error_at(it->first, path,
                              "a variable name must start with a letter or '_' and contain only letters, digits and '_', got \"" +
                                  name + "\""));
          continue;
        }
        double v = 0.0;
        if (!read_number(it->second, v)) {
          diag.add(p.error_at(it->second, path, "expected a finite number, got \"" +
                                                    (it->second.IsScalar() ? it->second.Scalar() : std::string("a structure")) +
                                                    "\""));
          continue;
        }
        if (initial_.count(name) != 0) {
          diag.add(p.error_at(it->first, path, "variable '" + name + "' is declared twice"));
          continue;
        }
        declared_.emplace_back(name, v);
        initial_[name] = v;
      }
    }
  }
  order_.clear();
  values_.clear();
  for (const auto& [name, v] : declared_) {
    order_.push_back(name);
    values_[name] = v;
  }
}

bool LongTermMemoryModule::has(const std::string& name) const { return values_.count(name) != 0; }

double LongTermMemoryModule::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("long-term memory '" + this->name() + "' has no variable '" + name + "'");
  return it->second;
}

double LongTermMemoryModule::initial(const std::string& name) const {
  auto it = initial_.find(name);
  if (it == initial_.end()) throw std::out_of_range("long-term memory '" + this->name() + "' declares no variable '" + name + "'");
  return it->second;
}

void LongTermMemoryModule::set(const std::string& name, double value) {
  auto it = values_.find(name);
  if (it == values_.end()) {
    order_.push_back(name);
    values_[name] = value;
  } else {
    it->second = value;
  }
  ctx().log().debug("{} = {}", name, value);
  ctx().emit("ltm_write", [&](Json& d) {
    d["name"] = name;
    d["value"] = value;
  });
}

void LongTermMemoryModule::clear() {
  order_.clear();
  values_.clear();
  for (const auto& [name, v] : declared_) {
    order_.push_back(name);
    values_[name] = v;
  }
  if (ctx().log().enabled(spdlog::level::debug)) ctx().log().debug("cleared: {}", summary());
  ctx().emit("ltm_clear", [&](Json& d) {
    for (const auto& [name, v] : declared_) d[name] = v;
  });
}

std::vector<std::string> LongTermMemoryModule::names() const { return order_; }

std::string LongTermMemoryModule::summary() const {
  if (order_.empty()) return "(no variables)";
  std::ostringstream os;
  for (std::size_t i = 0; i < order_.size(); ++i) {
    if (i) os << " ";
    os << order_[i] << "=" << values_.at(order_[i]);
  }
  return os.str();
}

}  // namespace lida::ltm

LIDA_PLUGIN(long_term_memory, registry) {
  registry.add_module(lida::ltm::LongTermMemoryModule::manifest(),
                      [] { return std::make_unique<lida::ltm::LongTermMemoryModule>(); });
}
