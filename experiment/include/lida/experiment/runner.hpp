#pragma once

// The experiment runner behind `lida experiment` (docs/experiments.md): builds one agent per
// unit of work, runs the protocol's units (in parallel if asked, over the ranks of an MPI job
// with --mpi), merges what they recorded in unit order and hands it to the protocol, which
// writes the result files. Every file is written atomically.

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <exception>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/common.h>

#include "lida/events.hpp"
#include "lida/experiment/distributed.hpp"
#include "lida/logging.hpp"
#include "lida/experiment/progress.hpp"
#include "lida/registry.hpp"

namespace lida {

// How to run an experiment (the command line's options).
struct ExperimentRequest {
  std::string file;
  std::string out_dir;
  std::optional<std::uint64_t> seed;  // --seed
  std::vector<std::string> sets;      // --set, as typed
  unsigned threads = 1;               // --threads
  // --mpi: distribute the units over the ranks of an MPI job (lida/distributed.hpp); only
  // rank 0 writes files and prints. Without an MPI build this is a usage error.
  bool mpi = false;
  // --rank-timeout: with mpi, how long rank 0 waits for a word from another rank before it
  // takes that rank for lost, writes the completed trials as an interrupted run does and ends
  // the job with exit code 1 (mpi::kDefaultRankTimeout says why five minutes).
  std::chrono::seconds rank_timeout = mpi::kDefaultRankTimeout;
  bool plots = true;                  // false: --no-plots (the file's `plots` still counts)
  // --strict: experiment_main returns 3 when a check of the protocol failed (see experiment_main).
  bool strict = false;
  // --overwrite: a DIR holding an earlier run's files is cleared of them first; --resume:
  // continue the run in DIR. Without either, a DIR that holds files is refused
  // (claim_output_dir in lida/experiment/output_lock.hpp).
  bool overwrite = false;
  bool resume = false;  // see run_experiment
  ProgressMode progress = ProgressMode::kLines;
  // Set (e.g. by a SIGINT handler) to stop: units finish their current trial and stop, the
  // completed trials are kept and written. nullptr: never.
  const std::atomic<bool>* stop = nullptr;
  // The signal that set `stop` (SIGINT, SIGTERM; 0 or nullptr: none known), for the exit code
  // (interrupt_exit_code) and, with mpi, for the other ranks of the job.
  const std::atomic<int>* stop_signal = nullptr;
  // Where the agents' logs go (nullptr: stderr).
  spdlog::sink_ptr log_sink;
  // --log: levels laid over every unit's agent once its configuration is built; they change
  // what the agents print, not effective_config.yaml or any result.
  LogOptions logs;
  // --trace-trials: the trials whose traces go to DIR/traces/ (lida/experiment/trial_traces.hpp),
  // chosen before anything runs; --trace-world: with the world's geometry and poses. They change
  // no other output. Not with mpi.
  std::vector<std::string> trace_trials;
  bool trace_world = false;
  // The Python interpreter for plot scripts (empty: $LIDA_PYTHON, else /usr/bin/python3).
  std::string python;
  // Directories searched for plot scripts before the built-in ones (see plot_script_dirs()).
  std::vector<std::string> plot_dirs;
};

struct ExperimentOutcome {
  std::string name;
  std::size_t trials_done = 0;
  std::size_t trials_total = 0;
  bool interrupted = false;
  // Interrupted: the signal that stopped the run (0: none known). With mpi in a job of several
  // ranks it is the job's, the same on every rank: rank 0's own, else the first another rank
  // reported to it, so that a rank told to stop by another exits as that rank does.
  int stop_signal = 0;
  Json summary;                        // what the protocol's write_outputs returned
  std::vector<std::string> files;      // written, relative to the output directory
  double seconds = 0.0;
  // Plotting: "" when it ran; otherwise the reason it did not (python or matplotlib missing).
  std::string plot_warning;
  // The finished units kept in DIR/.units for --resume (0 once the run completed: the folder
  // is removed), and how many were read from there.
  std::size_t units_saved = 0;
  std::size_t units_resumed = 0;
  // --resume of a run that had completed: nothing was run or written.
  bool already_complete = false;
};

// Runs an experiment: validates everything first (ConfigError with all problems), writes
// DIR/effective_config.yaml, runs every unit, merges the rows in unit order (so the files do
// not depend on the number of threads), calls the protocol's write_outputs and then its plot
// script. A failure while running (RuntimeError, I/O) is rethrown after the workers stopped;
// no result file is then written. Progress goes to `err`.
//
// Each unit that runs to its end is kept in DIR/.units as it finishes (UnitStore); the folder
// is removed once the run completes, and stays when it is interrupted or fails. With
// request.resume, DIR/effective_config.yaml must be the one this run writes, byte for byte
// (ConfigError naming the first differing line; ConfigError "nothing to resume" without one):
// the kept units are read back and only the others run, so that the files end as those of an
// uninterrupted run. A resumed run that had completed (no DIR/.units, a summary.json) runs and
// writes nothing (outcome.already_complete, its summary read from summary.json).
//
// With request.mpi (MPI is started if it is not yet) in a job of several ranks, every rank
// makes this call with the same request: rank 0 hands out the units one at a time, runs units
// itself, merges everything and writes every file (the bytes of a single process); the other
// ranks run the units they get, write and print nothing, and return rank 0's outcome (trials
// done, interrupted) or throw the failure rank 0 reports (docs/cluster.md).
ExperimentOutcome run_experiment(const ExperimentRequest& request, Registry& registry, std::ostream& out,
                                 std::ostream& err);

// The exit code of a run interrupted by `signal`: 143 (128 + 15) for SIGTERM, as if the signal had
// ended the process, and 130 (Ctrl-C) for SIGINT or an unknown signal.
inline int interrupt_exit_code(int signal) { return signal == SIGTERM ? 143 : 130; }

// run_experiment with the command line's exit codes: 0 done, 130 or 143 interrupted
// (interrupt_exit_code of outcome.stop_signal; the data of the completed trials written), 2 bad configuration (every error printed), 1 runtime failure; with
// request.strict, 3 when the protocol's summary (what write_outputs returned) says a check failed:
// its `passed` is false, or an entry of its `checks` is "fail" or has `passed: false`.
int experiment_main(const ExperimentRequest& request, Registry& registry, std::ostream& out, std::ostream& err);

// experiment_main's report of a failed run: prints "lida: configuration error…" with every
// diagnostic (a ConfigError, returns 2) or "lida: error: <what>" (anything else, returns 1).
// In an MPI job only rank 0 prints: run_experiment rethrows on the other ranks the failure that
// rank 0 reports, so that every rank exits with the same code.
int report_experiment_error(const std::exception_ptr& error, const ExperimentRequest& request, std::ostream& err);

}  // namespace lida
