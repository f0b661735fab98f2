#include "world_commands.hpp"

#include <unistd.h>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <lida/config.hpp>
#include <lida/experiment/output_lock.hpp>
#include <lida/experiment/plot_scripts.hpp>
#include <lida/experiment/process.hpp>
#include <lida/world_tool.hpp>

namespace lida::cli {
namespace {

// The world tools offering one command ("<world type>.<command>"), and its parsed options.
struct WorldCommand {
  std::string command;
  std::vector<const RegisteredType*> tools;
  std::string file;
  std::vector<std::string> sets;
  std::map<std::string, std::string> values;                // given single-valued options
  std::map<std::string, std::vector<std::string>> lists;    // given repeatable options
  std::map<std::string, bool> flags;
  std::map<std::string, CLI::Option*> options;              // by option name, to see which were given
  bool overwrite = false;                                   // --overwrite, for a tool with an `out` option
};

std::string world_type_of(const RegisteredType& tool) {
  const std::string& name = tool.manifest.type;
  return name.substr(0, name.rfind('.'));
}

// "youbot", "youbot or hand1d": the world types that offer the command.
std::string offered_by(const WorldCommand& c) {
  std::string s;
  for (std::size_t i = 0; i < c.tools.size(); ++i) s += (i == 0 ? "" : " or ") + world_type_of(*c.tools[i]);
  return s;
}

// The options as a map for validate_params: scalars as given, repeatable options as lists.
YAML::Node options_node(const WorldCommand& c) {
  YAML::Node n(YAML::NodeType::Map);
  for (const auto& [name, option] : c.options) {
    if (option->count() == 0) continue;
    if (auto v = c.values.find(name); v != c.values.end()) n[name] = v->second;
    if (auto vs = c.lists.find(name); vs != c.lists.end()) {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const auto& v : vs->second) list.push_back(v);
      n[name] = list;
    }
    if (c.flags.count(name)) n[name] = "true";
  }
  return n;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// Draws a figure a world tool asked for; says on `err` why not when it cannot (no Python, no
// matplotlib, the script failed) and on `out` which file it wrote.
void draw(const WorldToolPlot& plot, const std::string& command, std::ostream& out, std::ostream& err) {
  const std::string name = std::filesystem::path(plot.output).filename().string();
  const std::string python = plot_python("");
  if (::access(python.c_str(), X_OK) != 0) {
    err << command << ": " << name << " not written: " << python
        << " not found; install Python 3 with matplotlib (Debian: python3-matplotlib) and run " << plot.script;
    for (const std::string& a : plot.args) err << " " << a;
    err << "\n";
    return;
  }
  const ProcessResult check = run_process({python, "-c", "import matplotlib"}, true);
  if (!check.started || check.exit_code != 0) {
    err << command << ": " << name << " not written: " << python
        << " cannot import matplotlib (Debian: apt-get install python3-matplotlib)"
        << (check.started ? "" : ": " + check.error) << "\n";
    return;
  }
  std::vector<std::string> argv = {python, plot.script};
  argv.insert(argv.end(), plot.args.begin(), plot.args.end());
  const ProcessResult r = run_process(argv, true);
  if (!r.started || r.exit_code != 0) {
    err << command << ": " << name << " not written: " << plot.script << " failed"
        << (r.started ? " with exit code " + std::to_string(r.exit_code) : ": " + r.error) << "\n"
        << trimmed(r.output) << "\n";
    return;
  }
  out << "wrote " << plot.output << "\n";
}

int run_world_command(const WorldCommand& c, Registry& registry, std::ostream& out, std::ostream& err) {
  const std::string what = "`lida world " + c.command + "`";
  std::vector<Override> overrides;
  for (std::size_t i = 0; i < c.sets.size(); ++i) overrides.push_back(parse_override(c.sets[i], static_cast<int>(i)));
  const AgentConfig cfg = load_agent_config(c.file, overrides, registry);
  if (!cfg.world.present) throw ConfigError(c.file + ": no world section; " + what + " needs a " + offered_by(c) + " world");
  const RegisteredType* tool_type = nullptr;
  for (const RegisteredType* t : c.tools)
    if (world_type_of(*t) == cfg.world.type) tool_type = t;
  if (tool_type == nullptr) {
    Diagnostic d{cfg.world.mark.file, cfg.world.mark.line, cfg.world.mark.column, "world.type",
                 what + " runs the " + offered_by(c) + " world, got world type '" + cfg.world.type + "'"};
    throw ConfigError(std::vector<Diagnostic>{d});
  }
  Diagnostics diag;
  const Params options = validate_params(options_node(c), tool_type->manifest, "lida world " + c.command, "", diag);
  diag.throw_if_any();
  ExtensionRequest request;
  request.name = tool_type->manifest.type;
  request.where = cfg.world.mark;
  Extension<WorldTool> tool = registry.make_extension<WorldTool>(request, diag);
  diag.throw_if_any();
  // A tool that writes into --out DIR holds DIR for the run, its figures included.
  std::optional<OutputLock> lock;
  if (options.values().count("out") != 0 && !options.get_string("out").empty()) {
    const std::string& dir = options.get_string("out");
    lock.emplace(dir);
    const std::vector<std::string> files = tool->output_files();
    OutputKind kind;
    if (!files.empty()) {
      kind.marker = files.front();
      kind.names.assign(files.begin() + 1, files.end());
    }
    claim_output_dir(dir, kind, c.overwrite, false);
  }
  std::vector<WorldToolPlot> plots;
  const int code = tool->run(WorldToolRun{c.file, cfg.world, options, out, err, plots});
  if (code == 0)
    for (const WorldToolPlot& plot : plots) draw(plot, "lida world " + c.command, out, err);
  return code;
}

}  // namespace

void add_world_commands(CLI::App& app, CommandSet& set, Registry& registry) {
  auto* world = app.add_subcommand("world", "Worlds on their own, without an agent: the commands their types offer");
  world->require_subcommand(1);
  std::map<std::string, std::shared_ptr<WorldCommand>> commands;
  for (const RegisteredType* t : registry.extensions(WorldTool::kExtensionInterface)) {
    const std::string& name = t->manifest.type;
    const std::size_t dot = name.rfind('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == name.size()) continue;  // not "<world type>.<command>"
    auto& c = commands[name.substr(dot + 1)];
    if (!c) {
      c = std::make_shared<WorldCommand>();
      c->command = name.substr(dot + 1);
    }
    c->tools.push_back(t);
  }
  for (auto& [command, c] : commands) {
    const Manifest& first = c->tools.front()->manifest;
    auto* sub = world->add_subcommand(command, first.doc);
    sub->add_option("file", c->file, "world file (YAML with world: {type: " + offered_by(*c) + ", params: ...})")
        ->required();
    // The options of every world type offering the command; the first one's text for a shared name.
    for (const RegisteredType* t : c->tools) {
      for (const ParamSpec& p : t->manifest.params) {
        const std::string flag = "--" + p.name;
        if (sub->get_option_no_throw(flag) != nullptr) continue;
        if (p.type == ParamType::Bool) {
          c->options[p.name] = sub->add_flag(flag, c->flags[p.name], p.doc);
        } else if (p.type == ParamType::DoubleList || p.type == ParamType::StringList) {
          c->options[p.name] = sub->add_option(flag, c->lists[p.name], p.doc);
        } else {
          c->options[p.name] = sub->add_option(flag, c->values[p.name], p.doc);
        }
      }
    }
    sub->add_option("--set", c->sets, "override a value: key.path=value, e.g. world.params.dt=0.002 (repeatable)");
    if (c->options.count("out") != 0)
      sub->add_flag("--overwrite", c->overwrite, "when the --out directory holds an earlier run's files, remove them first");
    // An init-capture: capturing a structured binding itself needs a newer compiler (clang 16).
    set.add(sub, [command_state = c, &registry](std::istream&, std::ostream& out, std::ostream& err) {
      return run_world_command(*command_state, registry, out, err);
    });
  }
}

}  // namespace lida::cli
