#include "loaders.hpp"

#include <string>

#include <lida/config.hpp>
#include <lida/error.hpp>
#include <lida/experiment/experiment_file.hpp>
#include <lida/experiment/sweep_file.hpp>
#include <lida/registry.hpp>

namespace lida::fuzz {
namespace {

Registry& registry() {
  static Registry r = [] {
    Registry x;
    register_builtins(x);
    return x;
  }();
  return r;
}

// The name the input goes by: a file in the source tree's config folder of its kind, so that
// the seeds' relative paths (an experiment's agent file, a sweep's experiment) resolve.
std::string file_name(Loader loader) {
  const std::string config = std::string(LIDA_SOURCE_DIR) + "/config/";
  switch (loader) {
    case Loader::kAgent:
      return config + "agents/fuzz-input.yaml";
    case Loader::kExperiment:
      return config + "experiments/fuzz-input.yaml";
    case Loader::kSweep:
      return config + "sweeps/fuzz-input.yaml";
  }
  return config + "fuzz-input.yaml";
}

// An agent file's `plugins` are loaded as shared libraries: an invented path must not be
// opened by the fuzzer, so an input that names plugins stops after the YAML checks.
bool names_plugins(const std::string& text, const std::string& file) {
  const YAML::Node root = load_yaml_text(text, file);
  return root.IsMap() && root["plugins"];
}

}  // namespace

void load(Loader loader, const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string file = file_name(loader);
  try {
    switch (loader) {
      case Loader::kAgent:
        if (!names_plugins(text, file)) parse_agent_config(text, file, {}, registry());
        break;
      case Loader::kExperiment:
        parse_experiment(text, file, {}, registry());
        break;
      case Loader::kSweep:
        parse_sweep(text, file);
        break;
    }
  } catch (const ConfigError&) {
    // The answer to a bad file.
  }
}

}  // namespace lida::fuzz
