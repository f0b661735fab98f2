#include "validate_commands.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <spdlog/sinks/ostream_sink.h>

#include <lida/agent.hpp>
#include <lida/config.hpp>
#include <lida/experiment/experiment_file.hpp>
#include <lida/experiment/sweep.hpp>
#include <lida/registry.hpp>

#include "run_options.hpp"

namespace lida::cli {
namespace {

struct ValidateOptions {
  std::string file;
  std::vector<std::string> sets;
  std::string kind;  // empty: told by the file's keys
};

// The keys that one family of files has and the others do not. An agent file and a world file
// share their keys (a world file is an agent file with a world and no modules); name and seed
// belong to every kind and tell nothing.
struct Family {
  const char* kind;
  std::vector<std::string> keys;
};
const std::vector<Family>& families() {
  static const std::vector<Family> f = {
      {"experiment", {"agent", "protocol", "plots", "on_fault"}},
      {"sweep", {"experiment", "grid", "points", "set", "summary", "plot"}},
      {"agent", {"modules", "tasks", "world", "ticks", "plugins", "logging", "description"}},
  };
  return f;
}

constexpr const char* kKinds = "agent|experiment|sweep|world";

[[noreturn]] void cannot_tell(const std::string& file, const std::string& why) {
  throw ConfigError({Diagnostic{file, 0, 0, "", why + "; give --kind " + kKinds + " to check it as one"}});
}

// The kind of the file at `file` by its top-level keys: the family with the most of its own
// keys, an agent file without modules or tasks but with a world being a world file.
std::string kind_of(const std::string& file) {
  const YAML::Node root = load_yaml_file(file);
  const std::string needs =
      "an agent file has modules, a world file a world and no modules, an experiment file agent and "
      "protocol, a sweep file experiment and grid or points";
  if (!root.IsMap())
    cannot_tell(file, "cannot tell which kind of file this is: it " +
                          (root.IsNull() ? std::string("is empty") : "is " + describe_node(root) + ", not a map") + "; " +
                          needs);
  const Family* best = nullptr;
  std::size_t best_count = 0;
  bool tie = false;
  std::string found;  // "'protocol' is a key of an experiment file, 'grid' of a sweep file"
  for (const Family& f : families()) {
    std::size_t count = 0;
    std::string first;
    for (const auto& key : f.keys)
      if (root[key]) {
        if (count == 0) first = key;
        ++count;
      }
    if (count == 0) continue;
    const std::string article = f.kind[0] == 'a' || f.kind[0] == 'e' ? "an " : "a ";
    found += (found.empty() ? "'" + first + "' is a key of " : ", '" + first + "' of ") + article + f.kind + " file";
    if (count > best_count) {
      best = &f;
      best_count = count;
      tie = false;
    } else if (count == best_count) {
      tie = true;
    }
  }
  if (best == nullptr) cannot_tell(file, "cannot tell which kind of file this is: " + needs);
  if (tie) cannot_tell(file, "cannot tell which kind of file this is: " + found);
  const std::string kind = best->kind;
  if (kind == "agent" && !root["modules"] && !root["tasks"] && root["world"]) return "world";
  return kind;
}

// "1 module", "3 modules".
std::string count(std::size_t n, const std::string& noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

std::string shown(const std::string& path) { return std::filesystem::path(path).lexically_normal().string(); }

std::vector<Override> agent_overrides(const std::vector<std::string>& sets) {
  std::vector<Override> ovs;
  for (std::size_t i = 0; i < sets.size(); ++i) ovs.push_back(parse_override(sets[i], static_cast<int>(i)));
  return ovs;
}

// An agent file as `lida run` checks it: the file, then the agent built (the modules' and the
// world's own checks).
std::string validate_agent(const ValidateOptions& o, Registry& registry, std::ostream& err) {
  const AgentConfig cfg = load_agent_config(o.file, agent_overrides(o.sets), registry);
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(err, true);
  Agent agent(cfg, registry, sink);
  return "valid agent (" + count(cfg.modules.size(), "module") + ", " + count(cfg.tasks.size(), "task") +
         (cfg.world.present ? ", world " + cfg.world.type : std::string()) + ")";
}

// A world file as `lida world` reads it: the file, then its world built and reset (a youbot
// world reads its URDF), without the file's modules.
std::string validate_world(const ValidateOptions& o, Registry& registry, std::ostream& err) {
  AgentConfig cfg = load_agent_config(o.file, agent_overrides(o.sets), registry);
  if (!cfg.world.present)
    throw ConfigError({Diagnostic{o.file, 0, 0, "", "no world section; a world file has one (world: {type: …, params: …})"}});
  cfg.modules.clear();
  cfg.tasks.clear();
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(err, true);
  Agent agent(cfg, registry, sink);
  return "valid world (" + cfg.world.type + ")";
}

// An experiment file as `lida experiment` prepares it before the first trial: the file, its
// protocol configured, every condition's agent built.
std::string validate_experiment(const ValidateOptions& o, Registry& registry) {
  const PreparedExperiment e = prepare_experiment(o.file, split_experiment_overrides(o.sets, std::nullopt), registry);
  std::size_t units = 0, trials = 0;
  for (std::size_t c = 0; c < e.conditions.size(); ++c) {
    units += e.protocol->units(c);
    trials += e.protocol->units(c) * e.protocol->trials_per_unit(c);
  }
  return "valid experiment (protocol " + e.spec.protocol_type + ", " + count(e.conditions.size(), "condition") + ", " +
         count(units, "unit") + ", " + count(trials, "trial") + ")";
}

// A sweep file as `lida sweep` checks it before the first point: every point's experiment.
std::string validate_sweep_file(const ValidateOptions& o, Registry& registry) {
  SweepRequest req;
  req.file = o.file;
  req.sets = o.sets;
  const SweepPlan plan = validate_sweep(req, registry);
  const std::vector<std::string>& keys = plan.spec.keys;
  std::string over;
  if (keys.size() > 3) {
    over = " over " + count(keys.size(), "key");
  } else {
    for (const auto& k : keys) over += (over.empty() ? " over " : ", ") + k;
  }
  return "valid sweep (experiment " + shown(plan.spec.experiment_file) + ", " + count(plan.spec.points.size(), "point") +
         over + ")";
}

int run_validate(const ValidateOptions& o, std::ostream& out, std::ostream& err) {
  const std::string kind = o.kind.empty() ? kind_of(o.file) : o.kind;
  Registry registry = command_registry();
  std::string verdict;
  if (kind == "experiment")
    verdict = validate_experiment(o, registry);
  else if (kind == "sweep")
    verdict = validate_sweep_file(o, registry);
  else if (kind == "world")
    verdict = validate_world(o, registry, err);
  else
    verdict = validate_agent(o, registry, err);
  out << o.file << ": " << verdict << "\n";
  return 0;
}

}  // namespace

void add_validate_commands(CLI::App& app, CommandSet& set) {
  auto o = std::make_shared<ValidateOptions>();
  auto* sub = app.add_subcommand(
      "validate",
      "Check an agent, world, experiment or sweep file with the checks of the command that runs it; "
      "exit 0 when valid, 2 with all errors");
  sub->add_option("file", o->file, "the file (YAML); its kind is told by its keys")->required();
  sub->add_option("--set", o->sets,
                  "override before validating, as the file's command takes it (repeatable)");
  sub->add_option("--kind", o->kind, "check the file as this kind: agent, experiment, sweep or world")
      ->check(CLI::IsMember({"agent", "experiment", "sweep", "world"}));
  set.add(sub, [o](std::istream&, std::ostream& out, std::ostream& err) { return run_validate(*o, out, err); });
}

}  // namespace lida::cli
