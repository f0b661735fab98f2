#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "lida/logging.hpp"
#include "lida/messages.hpp"
#include "lida/params.hpp"
#include "lida/registry.hpp"

namespace lida {

// `--set key.path=value`: path segments are map keys, `[i]` indices, or the `name` of a
// list element (so `modules.pam.params.threshold=0.4` works).
struct Override {
  std::string path;
  std::string value;
  // How an error in it is named, in place of a file position: "--set[2] seed=x" (the
  // override as typed, with its index among the --set options), "--seed 7".
  std::string text;
};
// `index` is the override's place among the command's --set options (0 for the first); -1
// names it "--set key=value". Throws ConfigError.
Override parse_override(const std::string& arg, int index = -1);
// "--set[index] arg", or "--set arg" for index -1.
std::string override_label(const std::string& arg, int index);

struct ConnectionBinding {
  std::string name;
  std::vector<std::string> targets;
  SourceMark mark;
};

struct ModuleSpec {
  std::string name;
  std::string type;
  Params params;
  std::vector<ConnectionBinding> connections;
  SourceMark mark;
  const RegisteredType* registered = nullptr;
};

struct TaskSpec {
  std::string name;
  std::string type;
  std::string module;
  std::int64_t ticks_per_run = 1;
  std::int64_t delay = -1;  // first run after this many ticks; -1 = ticks_per_run
  int phase = 50;
  double jitter = 0.0;
  Params params;
  SourceMark mark;
  const RegisteredType* registered = nullptr;
};

struct WorldSpec {
  bool present = false;
  std::string type;
  Params params;
  SourceMark mark;
  const RegisteredType* registered = nullptr;
};

struct TickSpec {
  std::int64_t count = 1000;        // default length of `lida run`
  double duration_s = 0.01;         // simulated time of one tick
  double real_time_factor = 0.0;    // 0: as fast as possible; 1: one tick per duration_s
  std::string cycle_event = "broadcast";  // the event kind that starts a cognitive cycle
};

struct LoggingSpec {
  LogLevels levels;
  bool trace_tasks = false;  // one trace event per task run
};

// A validated agent file. Every parameter has its value (given or default).
struct AgentConfig {
  std::string file;
  std::string base_dir;
  std::string name = "agent";
  std::string description;
  std::uint64_t seed = 0;
  TickSpec ticks;
  std::vector<std::string> plugins;  // resolved paths, in load order
  WorldSpec world;
  std::vector<ModuleSpec> modules;
  std::vector<TaskSpec> tasks;
  LoggingSpec logging;

  const ModuleSpec* find_module(const std::string& name) const;
  // The effective configuration, defaults filled in, as YAML (`--print-config`).
  YAML::Node to_yaml() const;
};

// Reads, overrides and validates an agent file, loading the plugins it names into
// `registry`. Throws ConfigError carrying every problem found (file, line, column, key path).
AgentConfig load_agent_config(const std::string& path, const std::vector<Override>& overrides,
                              Registry& registry);
AgentConfig parse_agent_config(const std::string& text, const std::string& file,
                               const std::vector<Override>& overrides, Registry& registry);

// The largest configuration file read_config_file accepts.
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{64} << 20;

// Reads a configuration file whole: only a regular file (or a symlink to one) of at most
// kMaxConfigFileBytes; anything else (a directory, a device, a FIFO, a larger file) is a ConfigError
// that says what the path is. A FIFO is refused before it is opened, so it never blocks.
std::string read_config_file(const std::string& path);

// Loads a YAML file (read with read_config_file) strictly: a parse error, invalid UTF-8, a
// duplicate key (also nested), a second document or a custom tag is a ConfigError with its position.
YAML::Node load_yaml_file(const std::string& path);
YAML::Node load_yaml_text(const std::string& text, const std::string& file);

// Validates `node` (a map, or null for "all defaults") against a manifest's parameters.
Params validate_params(const YAML::Node& node, const Manifest& manifest, const std::string& file,
                       const std::string& path, Diagnostics& diag);

// Applies overrides to a YAML tree; returns the canonical path each override reached.
std::vector<std::pair<std::string, std::string>> apply_overrides(YAML::Node& root,
                                                                 const std::vector<Override>& overrides,
                                                                 Diagnostics& diag);

}  // namespace lida
