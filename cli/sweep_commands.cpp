#include "sweep_commands.hpp"

#include "experiment_commands.hpp"


#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <lida/distributed.hpp>
#include <lida/plugin.hpp>
#include <lida/registry.hpp>
#include <lida/sweep.hpp>

namespace lida::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_sweep_sigint(int) { g_stop = true; }

struct SweepOptions {
  std::string file;
  std::string out;
  std::int64_t seed = -1;
  std::vector<std::string> sets;
  unsigned threads = 1;
  bool mpi = false;
  bool no_plots = false;
  std::string progress = "auto";
};


int run_sweep_command(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  // Before anything else, on the main thread: only this thread will talk to the other ranks.
  // (Without an MPI build the sweep's validation reports --mpi as a usage error.)
  if (o.mpi && mpi_built()) start_mpi();
  Registry registry;
  register_builtins(registry);
  load_plugin_path(registry);

  SweepRequest req;
  req.file = o.file;
  req.out_dir = o.out;
  if (o.seed >= 0) req.seed = static_cast<std::uint64_t>(o.seed);
  req.sets = o.sets;
  req.threads = o.threads;
  req.mpi = o.mpi;
  req.plots = !o.no_plots;
  req.progress = progress_mode(o.progress, err);
  req.stop = &g_stop;

  g_stop = false;
  auto previous = std::signal(SIGINT, on_sweep_sigint);
  const int code = sweep_main(req, registry, out, err);
  std::signal(SIGINT, previous);
  return code;
}

}  // namespace

void add_sweep_commands(CLI::App& app, CommandSet& set) {
  auto o = std::make_shared<SweepOptions>();
  auto* sub = app.add_subcommand("sweep",
                                 "Run an experiment over a grid of parameter values, one complete experiment per point; "
                                 "exit 0 done, 130 interrupted (completed points kept), 2 bad configuration, 1 failure");
  sub->add_option("sweep", o->file, "sweep file (YAML)")->required();
  sub->add_option("--out", o->out, "output directory (created if needed): DIR/point-NNN/, sweep.csv, sweep.yaml, sweep.png")
      ->required();
  sub->add_option("--seed", o->seed, "every point's seed (overrides the sweep's and the experiment's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--set", o->sets,
                  "override for every point: protocol.params.x=v, agent.<key path>=v, seed=N (repeatable)");
  sub->add_option("--threads", o->threads, "run each point's units on this many threads (the outputs do not depend on it)")
      ->check(CLI::Range(1u, 1024u));
  sub->add_flag("--mpi", o->mpi, "run each point's units over the ranks of an MPI job (a build with -DLIDA_WITH_MPI=ON)");
  sub->add_flag("--no-plots", o->no_plots, "draw no plots (neither the points' nor sweep.png)");
  sub->add_option("--progress", o->progress, "progress on stderr: auto (a bar on a terminal), bar, lines, none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}));
  set.add(sub, [o](std::istream&, std::ostream& out, std::ostream& err) { return run_sweep_command(*o, out, err); });
}

}  // namespace lida::cli
