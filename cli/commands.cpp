#include "commands.hpp"
#include "command_set.hpp"
#include "world_commands.hpp"
#include "experiment_commands.hpp"
#include "sweep_commands.hpp"
#include "validate_commands.hpp"
#include "new_plugin_command.hpp"
#include "view_commands.hpp"
#include "bench_paper.hpp"
#include "option_checks.hpp"
#include "plugin_path.hpp"
#include "line_editor.hpp"
#include "live_view.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/ostream_sink.h>

#include <lida/agent.hpp>
#include <lida/experiment/distributed.hpp>
#include <lida/plugin.hpp>
#include <lida/stepper.hpp>
#include <lida/version.hpp>
#include <lida/viewer/page.hpp>

namespace lida::cli {
namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int signal) {
  g_signal = signal;
  g_interrupted = true;
}

struct RunOptions {
  std::string agent;
  std::int64_t ticks = -1;
  std::int64_t seed = -1;
  std::vector<std::string> sets;
  std::vector<std::string> logs;
  std::string trace;
  bool trace_world = false;
  bool step = false;
  bool view = false;
  int port = 8765;
  std::string bind;
  bool print_config = false;
  double real_time = -1.0;
};

std::vector<Override> overrides_from(const RunOptions& o) {
  std::vector<Override> out;
  if (o.seed >= 0) out.push_back(Override{"seed", std::to_string(o.seed), "--seed " + std::to_string(o.seed)});
  for (std::size_t i = 0; i < o.sets.size(); ++i) out.push_back(parse_override(o.sets[i], static_cast<int>(i)));
  return out;
}

// Whether the trace goes to standard output: `--trace -`, or a path naming the file that
// standard output is (/dev/stdout, /proc/self/fd/1), which is then written through `out` too,
// so that the two never overwrite each other.
bool trace_to_stdout(const std::string& path) {
  if (path == "-") return true;
  struct stat named {}, standard {};
  return ::stat(path.c_str(), &named) == 0 && ::fstat(STDOUT_FILENO, &standard) == 0 &&
         named.st_dev == standard.st_dev && named.st_ino == standard.st_ino;
}

Registry make_registry() {
  Registry reg;
  register_builtins(reg);
  load_path_plugins(reg);
  return reg;
}

int cmd_run(const RunOptions& o, std::istream& in, std::ostream& out, std::ostream& err) {
  // The world's geometry and poses go to a trace file or to the live page.
  if (o.trace_world && o.trace.empty() && !o.view) {
    err << "--trace-world requires --trace or --view\nRun with --help for more information.\n";
    return 2;
  }
  // Before anything is loaded or written.
  if (o.view && !viewer::viewer_page_available()) {
    err << "lida: --view: " << viewer::kViewerPageLeftOut << "\n";
    return 1;
  }
  Registry reg = make_registry();
  AgentConfig cfg = load_agent_config(o.agent, overrides_from(o), reg);
  parse_log_options(o.logs).apply_to(cfg.logging.levels);
  if (o.print_config) {
    YAML::Emitter e;
    e << cfg.to_yaml();
    out << e.c_str() << "\n";
    return 0;
  }
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(err, true);
  Agent agent(cfg, reg, sink);
  if (o.real_time >= 0) agent.set_real_time_factor(o.real_time);
  std::unique_ptr<TraceWriter> trace;
  const bool trace_out = !o.trace.empty() && trace_to_stdout(o.trace);
  if (!o.trace.empty()) {
    trace = trace_out ? std::make_unique<TraceWriter>(out) : std::make_unique<TraceWriter>(o.trace);
    agent.add_sink(trace.get());
  }
  agent.set_trace_world(o.trace_world);
  const std::int64_t ticks = o.ticks >= 0 ? o.ticks : cfg.ticks.count;
  std::unique_ptr<LiveView> view;
  if (o.view) {
    LiveViewOptions vo;
    if (!o.bind.empty()) vo.bind = o.bind;
    vo.port = o.port;
    viewer::PageOptions page;
    page.title = "lida: " + cfg.name + " (live)";
    page.live = true;
    view = std::make_unique<LiveView>(vo, viewer::viewer_page(page));
    agent.add_sink(view.get());
    const std::string url = view->start();
    if (!is_loopback(vo.bind))
      err << "lida: warning: --bind " << vo.bind
          << ": the live view, which controls the run, is reachable from other machines\n";
    err << "view: " << url << std::endl;
  }
  g_interrupted = false;
  g_signal = 0;
  auto previous_int = std::signal(SIGINT, on_stop_signal);
  auto previous_term = std::signal(SIGTERM, on_stop_signal);
  // A page that closes while its events are written must not end the run by SIGPIPE.
  auto previous_pipe = view ? std::signal(SIGPIPE, SIG_IGN) : SIG_DFL;
  bool quit = false;
  agent.start();
  if (o.step) {
    // A terminal gets line editing; other input is echoed, so a piped session reads like a typed one.
    const bool terminal = &in == &std::cin && ::isatty(STDIN_FILENO);
    auto stepper = terminal ? std::make_unique<Stepper>(agent, terminal_line_reader(), out, ticks)
                            : std::make_unique<Stepper>(agent, in, out, ticks, true);
    stepper->set_stop([] { return g_interrupted.load(); });
    quit = stepper->run();
  } else if (view) {
    StepControl control(agent, ticks);
    view->drive(control, [] { return g_interrupted.load(); });
  } else {
    agent.run_until([] { return g_interrupted.load(); }, ticks);
  }
  agent.stop();
  if (view) {
    view->end(agent.current_tick(), agent.current_cycle());
    agent.remove_sink(view.get());
  }
  std::signal(SIGINT, previous_int);
  std::signal(SIGTERM, previous_term);
  if (view) std::signal(SIGPIPE, previous_pipe);
  if (trace) {
    agent.remove_sink(trace.get());
    trace->close();
  }
  // With the trace on standard output, the closing line goes to standard error.
  (trace_out ? err : out) << "ran " << agent.current_tick() << " ticks, " << agent.current_cycle() << " cognitive cycles"
      << (quit ? " (quit)" : "") << (g_interrupted ? " (interrupted)" : "") << "\n";
  if (!g_interrupted) return 0;
  return g_signal == SIGTERM ? 143 : 130;
}

void print_manifest(const RegisteredType& t, bool markdown, std::ostream& out) {
  const Manifest& m = t.manifest;
  if (markdown) {
    out << "### `" << m.type << "` (" << (m.kind == TypeKind::Extension ? m.extension_interface : to_string(m.kind))
        << ")\n\n" << m.doc << "\n\n";
    if (!m.provides.empty()) {
      out << "Provides:";
      for (const auto& p : m.provides) out << " `" << p << "`";
      out << "\n\n";
    }
    if (!m.module_interface.empty()) out << "Runs on a module providing `" << m.module_interface << "`.\n\n";
    if (!m.params.empty()) {
      out << "| parameter | type | default | range | unit | meaning |\n|---|---|---|---|---|---|\n";
      for (const auto& p : m.params)
        out << "| `" << p.name << "` | " << to_string(p.type) << " | " << p.default_text() << " | " << p.range_text()
            << " | " << p.unit << " | " << p.doc << " |\n";
      out << "\n";
    }
    if (!m.connections.empty()) {
      out << "| connection | needs | required | multiple | meaning |\n|---|---|---|---|---|\n";
      for (const auto& c : m.connections)
        out << "| `" << c.name << "` | `" << c.interface << "` | " << (c.required ? "yes" : "no") << " | "
            << (c.multiple ? "yes" : "no") << " | " << c.doc << " |\n";
      out << "\n";
    }
    return;
  }
  out << "  " << m.type << "  [" << t.origin << "]\n      " << m.doc << "\n";
  if (!m.provides.empty()) {
    out << "      provides:";
    for (const auto& p : m.provides) out << " " << p;
    out << "\n";
  }
  if (!m.module_interface.empty()) out << "      runs on: " << m.module_interface << "\n";
  for (const auto& p : m.params) {
    out << "      " << p.name << " (" << to_string(p.type) << ") = " << p.default_text();
    const std::string range = p.range_text();
    if (!range.empty()) out << "  " << range;
    if (!p.unit.empty()) out << "  [" << p.unit << "]";
    out << "  " << p.doc << "\n";
  }
  for (const auto& c : m.connections)
    out << "      connection " << c.name << " -> " << c.interface << (c.required ? "" : " (optional)")
        << (c.multiple ? " (list)" : "") << "  " << c.doc << "\n";
}

int cmd_list(const std::vector<std::string>& plugins, const std::string& kind, bool markdown, std::ostream& out) {
  Registry reg = make_registry();
  for (const auto& p : plugins) load_plugin(reg, resolve_plugin(p, "."));
  // The kernel's kinds, then every interface that has extension types, as a kind of its own.
  std::vector<std::pair<std::string, std::vector<const RegisteredType*>>> groups;
  for (TypeKind k : {TypeKind::Module, TypeKind::Task, TypeKind::World, TypeKind::Protocol})
    groups.emplace_back(to_string(k), reg.of_kind(k));
  for (const auto& interface : reg.extension_interfaces()) groups.emplace_back(interface, reg.extensions(interface));
  if (!kind.empty()) {
    std::vector<std::string> kinds;
    for (const auto& [name, types] : groups) kinds.push_back(name);
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
      const std::string hint = did_you_mean(kind, kinds);
      std::string msg = "--kind " + kind + ": no such kind of type (" + (hint.empty() ? "expected one of:" : hint);
      if (hint.empty())
        for (const auto& k : kinds) msg += " " + k;
      throw ConfigError(msg + ")");
    }
  }
  for (const auto& [name, types] : groups) {
    if (!kind.empty() && kind != name) continue;
    if (markdown)
      out << "## " << name << " types\n\n";
    else
      out << name << " types (" << types.size() << "):\n";
    for (const auto* t : types) print_manifest(*t, markdown, out);
    if (!markdown) out << "\n";
  }
  return 0;
}

}  // namespace

int run_cli(const std::vector<std::string>& args, std::istream& in, std::ostream& out, std::ostream& err) {
  CLI::App app{"lida: a LIDA-style cognitive agent framework", "lida"};
  app.set_version_flag("--version", std::string("lida ") + kVersion);
  app.require_subcommand(1);

  RunOptions ro;
  auto* run = app.add_subcommand("run", "Run an agent file");
  run->add_option("agent", ro.agent, "agent file (YAML)")->required();
  run->add_option("--ticks", ro.ticks, "number of ticks (default: the file's ticks.count)")->check(integer_in(0));
  run->add_option("--seed", ro.seed, "seed (overrides the file's seed)")->check(integer_in(0));
  run->add_option("--set", ro.sets, "override a parameter: key.path=value (repeatable)");
  run->add_option("--log", ro.logs, "log level, or lida.<module>=LEVEL (repeatable)")->check(log_option());
  run->add_option("--trace", ro.trace, "write events as JSON lines to this file (- for standard output)");
  run->add_flag("--trace-world", ro.trace_world,
                "also trace the world's 3-D geometry and every tick's body poses (with --trace or --view)");
  auto* step_flag = run->add_flag("--step", ro.step, "step through cognitive cycles interactively (stdin)");
  auto* view_flag = run->add_flag("--view", ro.view, "serve the live viewer page and step the run from it (docs/viewer_live.md)")
                        ->excludes(step_flag);
  run->add_option("--port", ro.port, "the live view's port (default 8765; 0: any free port)")
      ->check(integer_in(0, 65535))
      ->needs(view_flag);
  run->add_option("--bind", ro.bind, "the live view's address (default 127.0.0.1; another is reachable from other machines)")
      ->needs(view_flag);
  run->add_flag("--print-config", ro.print_config, "print the effective configuration and exit");
  run->add_option("--real-time", ro.real_time, "pace ticks to wall time: factor × ticks.duration_s per tick (0 = off)")
      ->check(finite_number_from(0.0));

  CommandSet commands;
  add_validate_commands(app, commands);
  add_new_plugin_command(app, commands);

  std::vector<std::string> lplugins;
  std::string lkind;
  bool lmarkdown = false;
  auto* list = app.add_subcommand("list", "List every registered type (modules, tasks, worlds, protocols, extensions) with its parameters");
  list->add_option("--plugin", lplugins, "also load this plugin (repeatable)");
  list->add_option("--kind", lkind, "only this kind: module, task, world, protocol or an extension interface (e.g. lida.eta_policy)");
  list->add_flag("--markdown", lmarkdown, "print Markdown (the configuration reference in docs/)");

  auto* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  std::int64_t btasks = 100, bticks = 100000;
  auto* btick = bench->add_subcommand("tick", "Scheduler throughput: N trivial tasks with periods 1,5,5,10,15,50");
  btick->add_option("--tasks", btasks, "number of tasks")->check(integer_in(1, 1000000));
  btick->add_option("--ticks", bticks, "number of ticks")->check(integer_in(1));

  std::int64_t sdm_locations = 10000, sdm_bits = 1000, sdm_ops = 2000;
  auto* bsdm = bench->add_subcommand(
      "sdm", "Sparse distributed memory: K writes then K reads (radius 0.451 × bits, as Java LIDA's TEM)");
  bsdm->add_option("--locations", sdm_locations, "hard locations (default 10000)")->check(integer_in(1, 10000000));
  bsdm->add_option("--bits", sdm_bits, "address and word length in bits (default 1000)")->check(integer_in(1, 100000));
  bsdm->add_option("--ops", sdm_ops, "writes, and as many reads (default 2000)")->check(integer_in(1, 100000000));

  PaperBenchRequest bpaper;
  auto* bpaper_cmd = bench->add_subcommand(
      "paper", "Agent overhead: the same trials through the full agent and as bare physics replaying its motor commands");
  bpaper_cmd->add_option("--experiment", bpaper.experiment, "experiment file (default: config/experiments/paper.yaml)");
  bpaper_cmd->add_option("--trials", bpaper.trials, "trials per pass, split over the conditions (default 300)")
      ->check(integer_in(1));
  bpaper_cmd->add_option("--repeats", bpaper.repeats, "timed passes; medians are printed (default 3)")
      ->check(integer_in(1, std::numeric_limits<int>::max()));
  bpaper_cmd->add_option("--set", bpaper.sets, "override a parameter, as for `lida experiment` (repeatable)");
  bpaper_cmd->add_option("--seed", bpaper.seed, "seed (overrides the experiment's)")->check(integer_in(0));

  commands.add(run, [&](std::istream& i, std::ostream& o, std::ostream& e) { return cmd_run(ro, i, o, e); });
  commands.add(list, [&](std::istream&, std::ostream& o, std::ostream&) { return cmd_list(lplugins, lkind, lmarkdown, o); });
  commands.add(btick, [&](std::istream&, std::ostream& o, std::ostream&) {
    const TickBenchResult r = bench_tick(btasks, bticks);
    o << "ticks_per_s=" << static_cast<std::int64_t>(r.ticks_per_s()) << " task_runs=" << r.task_runs << " tasks=" << r.tasks
      << " ticks=" << r.ticks << " seconds=" << r.seconds << "\n";
    return 0;
  });
  commands.add(bsdm, [&](std::istream&, std::ostream& o, std::ostream&) {
    const SdmBenchResult r = bench_sdm(sdm_locations, sdm_bits, sdm_ops);
    o << "writes_per_s=" << static_cast<std::int64_t>(r.writes_per_s()) << " reads_per_s="
      << static_cast<std::int64_t>(r.reads_per_s()) << " locations=" << r.locations << " bits=" << r.bits
      << " ops=" << r.ops << " mean_active=" << r.mean_active << "\n";
    return 0;
  });
  commands.add(bpaper_cmd, [&](std::istream&, std::ostream& o, std::ostream&) {
    Registry registry = make_registry();
    o << format_paper_bench(bench_paper(bpaper, registry));
    return 0;
  });
  // The world tools `lida world` offers: built in, and those of the LIDA_PLUGIN_PATH plugins
  // when the command is `lida world` (other commands do not load the plugins twice).
  Registry world_types;
  try {
    register_builtins(world_types);
    if (!args.empty() && args.front() == "world") load_path_plugins(world_types);
  } catch (const ConfigError& e) {
    err << "lida: configuration error" << (e.diagnostics().size() > 1 ? "s" : "") << ":\n";
    for (const auto& d : e.diagnostics()) err << "  " << d.format() << "\n";
    return 2;
  }
  add_world_commands(app, commands, world_types);
  add_experiment_commands(app, commands);
  add_sweep_commands(app, commands);
  add_view_commands(app, commands);

  try {
    std::vector<std::string> rev(args.rbegin(), args.rend());
    app.parse(rev);
  } catch (const CLI::ParseError& e) {
    // Under mpirun or srun every rank parses the same command line; a usage error is told
    // once, by rank 0 (--help and --version too).
    if (launcher_rank() > 0) {
      std::ostringstream discard;
      const int code = app.exit(e, discard, discard);
      return code == 0 ? 0 : 2;
    }
    const int code = app.exit(e, out, err);
    return code == 0 ? 0 : 2;
  }

  try {
    const int code = commands.dispatch(in, out, err);
    if (code >= 0) return code;
  } catch (const ConfigError& e) {
    err << "lida: configuration error" << (e.diagnostics().size() > 1 ? "s" : "") << ":\n";
    for (const auto& d : e.diagnostics()) err << "  " << d.format() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "lida: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}

}  // namespace lida::cli
