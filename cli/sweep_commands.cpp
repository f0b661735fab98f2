#include "sweep_commands.hpp"

#include <atomic>
#include <memory>
#include <string>

#include <lida/experiment/distributed.hpp>
#include <lida/experiment/sweep.hpp>
#include <lida/registry.hpp>

#include "option_checks.hpp"
#include "run_options.hpp"

namespace lida::cli {
namespace {

int run_sweep_command(const RunOptions& o, std::ostream& out, std::ostream& err) {
  // Before anything else, on the main thread: only this thread will talk to the other ranks.
  // (Without an MPI build the sweep's validation reports --mpi as a usage error.)
  if (o.mpi && mpi_built()) start_mpi(std::chrono::seconds(o.rank_timeout));
  Registry registry = command_registry();
  return run_interruptible([&](const std::atomic<bool>* stop, const std::atomic<int>* signal) {
    SweepRequest req;
    fill_request(req, o, stop, signal, err);
    return sweep_main(req, registry, out, err);
  });
}

}  // namespace

void add_sweep_commands(CLI::App& app, CommandSet& set) {
  auto o = std::make_shared<RunOptions>();
  auto* sub = app.add_subcommand("sweep",
                                 "Run an experiment over a grid of parameter values, one complete experiment per point; "
                                 "exit 0 done, 130 interrupted by Ctrl-C and 143 by SIGTERM (completed points kept), 2 bad configuration, 1 failure");
  sub->add_option("sweep", o->file, "sweep file (YAML)")->required();
  sub->add_option("--out", o->out, "output directory (created if needed): DIR/point-NNN/, sweep.csv, sweep.yaml, sweep.png")
      ->required()
      ->check(non_empty_path());
  sub->add_option("--seed", o->seed, "every point's seed (overrides the sweep's and the experiment's)")
      ->check(integer_in(0));
  sub->add_option("--set", o->sets,
                  "override for every point: protocol.params.x=v, agent.<key path>=v, seed=N (repeatable)");
  sub->add_option("--threads", o->threads, "run each point's units on this many threads (the outputs do not depend on it)")
      ->check(integer_in(1, 1024));
  auto* mpi =
      sub->add_flag("--mpi", o->mpi, "run each point's units over the ranks of an MPI job (a build with -DLIDA_WITH_MPI=ON)");
  add_rank_timeout_option(*sub, *o, mpi);
  sub->add_flag("--no-plots", o->no_plots, "draw no plots (neither the points' nor sweep.png)");
  sub->add_flag("--resume", o->resume,
                "continue the interrupted sweep in --out (the same files and options): finished points are kept, "
                "the interrupted one resumes, and the files end as those of an uninterrupted sweep");
  sub->add_flag("--overwrite", o->overwrite, "when DIR holds an earlier sweep's files, remove them first (only lida's own files)");
  sub->add_option("--log", o->logs,
                  "log level of every unit's agent, or lida.<module>=LEVEL one logger's (repeatable); "
                  "changes no output file")
      ->check(log_option());
  sub->add_option("--progress", o->progress, "progress on stderr: auto (a bar on a terminal), bar, lines, none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}));
  set.add(sub, [o](std::istream&, std::ostream& out, std::ostream& err) { return run_sweep_command(*o, out, err); });
}

}  // namespace lida::cli
