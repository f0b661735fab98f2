#include "lida/experiment/experiment_file.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>

#include <spdlog/sinks/null_sink.h>

#include "lida/agent.hpp"
#include "lida/format.hpp"
#include "lida/yaml_source.hpp"

namespace lida {
namespace fs = std::filesystem;

namespace {

using Reader = detail::YamlSource;
using detail::read_bool;
using detail::read_seed;
using detail::read_string;
using detail::unknown_keys;

ExperimentSpec parse_root(YAML::Node root, const std::string& file, const SplitOverrides& ov, const Registry& registry) {
  Diagnostics diag;
  ExperimentSpec spec;
  spec.file = file;
  spec.base_dir = fs::path(file).parent_path().string();
  if (spec.base_dir.empty()) spec.base_dir = ".";
  spec.name = fs::path(file).stem().string();
  spec.agent_overrides = ov.agent;
  spec.override_texts = ov.texts;
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  Reader r{file, diag, {}};
  if (!root.IsMap()) {
    r.error(root, "", "expected a map with the keys name, agent, seed, protocol, plots; got " + describe_node(root));
    diag.throw_if_any();
  }
  r.overridden = apply_overrides(root, ov.experiment, diag);

  if (auto n = root["name"]) read_string(r, n, "name", spec.name);
  if (auto n = root["agent"]) {
    std::string agent;
    if (read_string(r, n, "agent", agent)) {
      fs::path p(agent);
      if (p.is_relative()) p = fs::path(spec.base_dir) / p;
      spec.agent_file = p.lexically_normal().string();
      std::error_code ec;
      if (!fs::is_regular_file(spec.agent_file, ec))
        r.error(n, "agent", "cannot read the agent file '" + spec.agent_file + "' (the path is relative to the experiment file)");
    }
  } else {
    r.error(root, "", "missing required key 'agent' (the agent file, relative to this file)");
  }
  if (auto n = root["seed"]) read_seed(r, n, "seed", spec.seed);
  if (auto n = root["plots"]) read_bool(r, n, "plots", spec.plots);
  if (auto n = root["on_fault"]) {
    if (!n.IsScalar() || (n.Scalar() != "stop" && n.Scalar() != "continue"))
      r.error(n, "on_fault", "expected stop or continue, got " + describe_node(n));
    else
      spec.on_fault = n.Scalar();
  }
  if (auto pn = root["protocol"]) {
    if (!pn.IsMap()) {
      r.error(pn, "protocol", "expected a map with 'type' and 'params', got " + describe_node(pn));
    } else {
      YAML::Node tn = pn["type"];
      if (!tn) {
        r.error(pn, "protocol", "missing required key 'type' (a protocol type: run `lida list --kind protocol`)");
      } else if (read_string(r, tn, "protocol.type", spec.protocol_type)) {
        const RegisteredType* rt = registry.find(spec.protocol_type);
        if (rt != nullptr && rt->manifest.kind != TypeKind::Protocol) {
          r.error(tn, "protocol.type", "'" + spec.protocol_type + "' is a " + to_string(rt->manifest.kind) +
                                           " type, not a protocol type");
        } else if (rt == nullptr) {
          std::vector<std::string> names;
          for (const auto* t : registry.of_kind(TypeKind::Protocol)) names.push_back(t->manifest.type);
          std::string msg = "unknown protocol type '" + spec.protocol_type + "'";
          const std::string hint = did_you_mean(spec.protocol_type, names);
          msg += hint.empty() ? " (run `lida list --kind protocol` to see the registered types)" : " (" + hint + ")";
          r.error(tn, "protocol.type", msg);
        } else {
          spec.protocol = rt;
          Diagnostics pd;
          spec.protocol_params = validate_params(pn["params"], rt->manifest, file, "protocol.params", pd);
          for (Diagnostic d : pd.items()) {
            if (const std::string* o = r.override_for(d.path)) {
              d.file = *o;
              d.line = d.column = 0;
            }
            diag.add(d);
          }
          // Parameters set by --set point at the override, not at a file position.
          for (const auto& name : spec.protocol_params.order()) {
            const std::string path = "protocol.params." + name;
            const std::string* o = r.override_for(path);
            auto it = spec.protocol_params.values().find(name);
            if (o != nullptr && it != spec.protocol_params.values().end()) {
              const ParamValue v = it->second;
              spec.protocol_params.set(name, v, SourceMark{*o, 0, 0, path}, true);
            }
          }
        }
      }
      unknown_keys(r, pn, "protocol", {"type", "params"});
    }
  } else {
    r.error(root, "", "missing required key 'protocol' (a map with 'type' and 'params')");
  }
  unknown_keys(r, root, "", {"name", "agent", "seed", "protocol", "plots", "on_fault"});
  diag.throw_if_any();
  return spec;
}

}  // namespace

void tidy_numbers(YAML::Node n) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) tidy_numbers(it->second);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) tidy_numbers(n[i]);
  } else if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s.empty() || s.find_first_of(".eE") == std::string::npos) return;
    double v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v)) n = format_number(v);
  }
}

SplitOverrides split_experiment_overrides(const std::vector<std::string>& sets, std::optional<std::uint64_t> seed) {
  SplitOverrides out;
  std::vector<Diagnostic> bad;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const std::string& s = sets[i];
    Override o;
    try {
      o = parse_override(s, static_cast<int>(i));
    } catch (const ConfigError& e) {
      bad.insert(bad.end(), e.diagnostics().begin(), e.diagnostics().end());
      continue;
    }
    out.texts.push_back(s);
    if (o.path == "agent" || o.path.rfind("agent[", 0) == 0) {
      bad.push_back(Diagnostic{o.text, 0, 0, o.path,
                               "the agent file is set by 'agent'; to change a value in it use agent.<key path>=value "
                               "(e.g. agent.modules.sms.params.eta=0.6)"});
    } else if (o.path.rfind("agent.", 0) == 0) {
      out.agent.push_back(Override{o.path.substr(6), o.value, o.text});
    } else {
      out.experiment.push_back(o);
    }
  }
  if (seed) {
    const std::string v = std::to_string(*seed);
    out.experiment.push_back(Override{"seed", v, "--seed " + v});
    out.texts.push_back("seed=" + v);
  }
  if (!bad.empty()) throw ConfigError(bad);
  return out;
}

ExperimentSpec parse_experiment(const std::string& text, const std::string& file, const SplitOverrides& overrides,
                                const Registry& registry) {
  return parse_root(load_yaml_text(text, file), file, overrides, registry);
}

ExperimentSpec load_experiment(const std::string& path, const SplitOverrides& overrides, const Registry& registry) {
  return parse_root(load_yaml_file(path), path, overrides, registry);
}

YAML::Node ExperimentSpec::to_yaml() const {
  YAML::Node n(YAML::NodeType::Map);
  n["name"] = name;
  n["file"] = file;
  n["agent"] = agent_file;
  n["seed"] = seed;
  n["plots"] = plots;
  n["on_fault"] = on_fault;
  n["protocol"]["type"] = protocol_type;
  n["protocol"]["params"] = params_to_yaml(protocol_params);
  if (!override_texts.empty())
    for (const auto& t : override_texts) n["overrides"].push_back(t);
  return n;
}

std::vector<ConditionConfig> build_conditions(const ExperimentSpec& spec, const Protocol& protocol, Registry& registry) {
  std::vector<ConditionConfig> out;
  Diagnostics all;
  std::set<std::string> seen;
  auto add = [&](const std::vector<Diagnostic>& ds) {
    for (const auto& d : ds)
      if (seen.insert(d.format()).second) all.add(d);
  };
  auto null_sink = std::make_shared<spdlog::sinks::null_sink_mt>();
  for (const auto& [label, overrides] : protocol.conditions()) {
    ConditionConfig c;
    c.label = label;
    c.overrides = overrides;
    std::vector<Override> ovs = spec.agent_overrides;
    bool good = true;
    for (const auto& text : overrides) {
      try {
        Override o = parse_override(text);
        o.text = override_label(text, -1) + " (protocol condition '" + label + "')";
        ovs.push_back(o);
      } catch (const ConfigError& e) {
        add(e.diagnostics());
        good = false;
      }
    }
    if (!good) continue;
    try {
      c.agent = load_agent_config(spec.agent_file, ovs, registry);
      Agent probe(c.agent, registry, null_sink);  // the modules' own checks
    } catch (const ConfigError& e) {
      add(e.diagnostics());
      continue;
    }
    out.push_back(std::move(c));
  }
  all.throw_if_any();
  return out;
}

PreparedExperiment prepare_experiment(const std::string& file, const SplitOverrides& overrides, Registry& registry) {
  PreparedExperiment p;
  p.spec = load_experiment(file, overrides, registry);
  p.protocol = configured_protocol(p.spec);
  p.conditions = build_conditions(p.spec, *p.protocol, registry);
  return p;
}

std::unique_ptr<Protocol> configured_protocol(const ExperimentSpec& spec) {
  std::unique_ptr<Protocol> protocol = spec.protocol->make_protocol();
  Diagnostics diag;
  protocol->configure(spec.protocol_params, diag);
  diag.throw_if_any();
  return protocol;
}

UnitSeeds unit_seeds(std::uint64_t experiment_seed, std::size_t unit) {
  const Rng unit_rng = Rng(experiment_seed).derive(static_cast<std::uint64_t>(unit));
  // Agent seeds are non-negative int64 (an agent file's `seed`).
  return UnitSeeds{unit_rng.derive("agent").next_u64() >> 1, unit_rng.derive("protocol")};
}

}  // namespace lida
