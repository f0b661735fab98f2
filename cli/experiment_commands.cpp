#include "experiment_commands.hpp"

#include <atomic>
#include <memory>
#include <string>

#include <lida/experiment/distributed.hpp>
#include <lida/experiment/runner.hpp>
#include <lida/registry.hpp>

#include "option_checks.hpp"
#include "run_options.hpp"

namespace lida::cli {
namespace {

struct ExperimentOptions : RunOptions {
  bool strict = false;
  std::vector<std::string> trace_trials;
  bool trace_world = false;
};

int run_experiment_command(const ExperimentOptions& o, std::ostream& out, std::ostream& err) {
  if (o.mpi) {
    if (!mpi_built()) {
      err << "lida: --mpi needs a build with -DLIDA_WITH_MPI=ON\n";
      return 2;
    }
    // Before anything else, on the main thread: only this thread will talk to the other ranks.
    start_mpi(std::chrono::seconds(o.rank_timeout));
  }
  Registry registry = command_registry();
  return run_interruptible([&](const std::atomic<bool>* stop, const std::atomic<int>* signal) {
    ExperimentRequest req;
    fill_request(req, o, stop, signal, err);
    req.strict = o.strict;
    req.trace_trials = o.trace_trials;
    req.trace_world = o.trace_world;
    return experiment_main(req, registry, out, err);
  });
}

}  // namespace

void add_experiment_commands(CLI::App& app, CommandSet& set) {
  auto o = std::make_shared<ExperimentOptions>();
  auto* sub = app.add_subcommand("experiment",
                                 "Run an experiment file: its protocol's trials on agents built from its agent file; "
                                 "exit 0 done, 130 interrupted by Ctrl-C and 143 by SIGTERM (completed trials kept), 2 bad configuration, 1 failure, "
                                 "3 a check failed (with --strict)");
  sub->add_option("experiment", o->file, "experiment file (YAML)")->required();
  sub->add_option("--out", o->out, "output directory (created if needed)")->required()->check(non_empty_path());
  sub->add_option("--seed", o->seed, "seed (overrides the experiment file's seed)")->check(integer_in(0));
  sub->add_option("--set", o->sets,
                  "override: protocol.params.x=v, agent.<key path>=v for the agent file, seed=N (repeatable)");
  sub->add_option("--threads", o->threads, "run units on this many threads (the outputs do not depend on it)")
      ->check(integer_in(1, 1024));
  auto* mpi = sub->add_flag("--mpi", o->mpi,
                            "distribute the units over the ranks of an MPI job (mpirun, srun); rank 0 writes the "
                            "outputs, which do not depend on the number of ranks (docs/cluster.md)");
  add_rank_timeout_option(*sub, *o, mpi);
  sub->add_flag("--no-plots", o->no_plots, "do not run the protocol's plot script");
  sub->add_flag("--resume", o->resume,
                "continue the interrupted run in --out (the same files and options; --threads may differ): only the "
                "units it did not finish run, and the files end as those of an uninterrupted run");
  sub->add_flag("--overwrite", o->overwrite,
                "when DIR holds an earlier run's files, remove them first (only lida's own files; see docs/experiments.md)");
  sub->add_option("--log", o->logs,
                  "log level of every unit's agent, or lida.<module>=LEVEL one logger's (repeatable); "
                  "changes no output file")
      ->check(log_option());
  sub->add_flag("--strict", o->strict,
                "exit 3 when a check of the protocol failed (the summary's passed is false or a check is a fail)");
  auto* trace_trials = sub->add_option(
      "--trace-trials", o->trace_trials,
      "write the trace of the trial CONDITION:KEY=VALUE[:KEY=VALUE…] chooses (e.g. exp2:rate=0.1:sequence=0:trial=30) "
      "to DIR/traces/; changes no other output (repeatable; docs/experiments.md)");
  sub->add_flag("--trace-world", o->trace_world, "with --trace-trials: also the world's 3-D geometry and body poses")
      ->needs(trace_trials);
  sub->add_option("--progress", o->progress, "progress on stderr: auto (a bar on a terminal), bar, lines, none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}));
  set.add(sub, [o](std::istream&, std::ostream& out, std::ostream& err) { return run_experiment_command(*o, out, err); });
}

}  // namespace lida::cli
