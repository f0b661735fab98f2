#pragma once

// Experiment files (docs/experiments.md): an experiment file names an agent file and a protocol;
// reading one checks it against the registry, and each of the protocol's conditions becomes the
// agent file with that condition's overrides.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "lida/config.hpp"
#include "lida/protocol.hpp"
#include "lida/random.hpp"
#include "lida/registry.hpp"

namespace lida {

// A validated experiment file.
//
//   name: wolpert1995                 # optional, default: the file name without extension
//   agent: ../agents/wolpert_hand.yaml   # required, relative to this file
//   seed: 1                           # optional, default 0
//   protocol:
//     type: wolpert1995               # a registered protocol type
//     params: {movements: 2400}       # checked against the type's manifest
//   plots: true                       # optional, default true: run the protocol's plot script
//   on_fault: stop                    # optional: stop | continue (see ExperimentSpec::on_fault)
struct ExperimentSpec {
  std::string file;
  std::string base_dir;
  std::string name;
  std::string agent_file;  // as resolved against base_dir
  std::uint64_t seed = 0;
  bool plots = true;
  // What a runtime failure of a unit (e.g. a world that went unstable) does: "stop" ends the
  // experiment with exit code 1; "continue" ends only that unit, keeps its completed trials,
  // lists the failure in faults.json and goes on with the other units.
  std::string on_fault = "stop";
  std::string protocol_type;
  Params protocol_params;
  const RegisteredType* protocol = nullptr;
  // `--set agent.<path>=value`, with the `agent.` prefix removed, for the agent file.
  std::vector<Override> agent_overrides;
  // Every --set as typed, for the record in effective_config.yaml.
  std::vector<std::string> override_texts;

  // The experiment with every default filled in.
  YAML::Node to_yaml() const;
};

// Splits command-line overrides: `agent.…` go to the agent file (prefix removed), everything
// else (`protocol.params.x`, `seed`, `plots`, `name`) to the experiment file. `seed` is the
// value of --seed (as `seed=N`, applied after the --set list). Throws ConfigError for a
// malformed override.
struct SplitOverrides {
  std::vector<Override> experiment;
  std::vector<Override> agent;
  std::vector<std::string> texts;
};
SplitOverrides split_experiment_overrides(const std::vector<std::string>& sets,
                                          std::optional<std::uint64_t> seed);

// Reads, overrides and validates an experiment file (not the agent file). Throws ConfigError
// with every problem found (file:line:col and key path, or the override's text).
ExperimentSpec load_experiment(const std::string& path, const SplitOverrides& overrides,
                               const Registry& registry);
ExperimentSpec parse_experiment(const std::string& text, const std::string& file,
                                const SplitOverrides& overrides, const Registry& registry);

// One agent variant of an experiment: the protocol's condition applied to the agent file.
struct ConditionConfig {
  std::string label;
  std::vector<std::string> overrides;  // the condition's own overrides, as the protocol gave them
  AgentConfig agent;
};

// Builds the agent configuration of every condition (the agent file with the experiment's
// agent overrides, then the condition's), loading the plugins it names into `registry`, and
// builds one agent of each to run the modules' own checks. Throws ConfigError with every
// problem of every condition (each reported once).
std::vector<ConditionConfig> build_conditions(const ExperimentSpec& spec, const Protocol& protocol,
                                              Registry& registry);

// An experiment ready to run: the file read and checked, its protocol configured, every
// condition's agent configuration built and checked. Throws ConfigError with every problem.
struct PreparedExperiment {
  ExperimentSpec spec;
  std::unique_ptr<Protocol> protocol;
  std::vector<ConditionConfig> conditions;
};
PreparedExperiment prepare_experiment(const std::string& file, const SplitOverrides& overrides, Registry& registry);

// A new protocol of the spec's type configured with its parameters (each unit has its own).
// Throws ConfigError.
std::unique_ptr<Protocol> configured_protocol(const ExperimentSpec& spec);

// The random streams of unit `unit` (numbered over all conditions, in condition order), as every
// run of an experiment derives them from its seed: the seed of the unit's agent and the stream
// its protocol draws from (UnitRunner::rng). They depend on nothing else, so the outputs do not
// depend on threads, ranks or the order units run in.
struct UnitSeeds {
  std::uint64_t agent_seed = 0;
  Rng protocol_rng;
};
UnitSeeds unit_seeds(std::uint64_t experiment_seed, std::size_t unit);

// yaml-cpp writes doubles with 17 digits (0.6 as 0.59999999999999998); rewrites every scalar
// of `n` that reads as a non-integer number in its shortest exact form (format_number).
void tidy_numbers(YAML::Node n);

}  // namespace lida
