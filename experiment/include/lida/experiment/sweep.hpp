#pragma once

// Parameter sweeps behind `lida sweep` (docs/sweeps.md): a sweep file names an experiment file
// and the values of a few of its keys (anything `lida experiment --set` accepts); each
// combination is a point, run as a complete experiment into its own directory, one after
// another. Every point is validated before the first one runs. The sweep's own files
// (sweep.yaml, sweep.csv, checks.csv, sweep.png) list the points next to chosen values of their
// summaries.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/common.h>

#include "lida/events.hpp"
#include "lida/logging.hpp"
#include "lida/experiment/progress.hpp"
#include "lida/experiment/runner.hpp"
#include "lida/experiment/summary_path.hpp"
#include "lida/experiment/sweep_file.hpp"
#include "lida/registry.hpp"

namespace lida {

// How to run a sweep (the command line's options).
struct SweepRequest {
  std::string file;
  std::string out_dir;
  std::optional<std::uint64_t> seed;  // --seed: every point's seed (replaces the file's `seed`)
  std::vector<std::string> sets;      // --set: every point, after the file's `set`
  unsigned threads = 1;               // --threads, for each point's units
  bool mpi = false;                   // --mpi, passed to each point (ExperimentRequest::mpi)
  std::chrono::seconds rank_timeout = mpi::kDefaultRankTimeout;  // --rank-timeout, as ExperimentRequest's
  bool plots = true;                  // false: --no-plots (no per-point plots, no sweep.png)
  bool overwrite = false;             // --overwrite: clear an earlier sweep's files from DIR first
  bool resume = false;                // --resume: continue the sweep in out_dir (see run_sweep)
  ProgressMode progress = ProgressMode::kLines;
  const std::atomic<bool>* stop = nullptr;  // set to stop (SIGINT); nullptr: never
  const std::atomic<int>* stop_signal = nullptr;  // the signal that set it (ExperimentRequest::stop_signal)
  spdlog::sink_ptr log_sink;                // the agents' logs (nullptr: stderr)
  LogOptions logs;                          // --log, for every point (ExperimentRequest::logs)
  std::string python;                       // as ExperimentRequest::python
  std::vector<std::string> plot_dirs;       // as ExperimentRequest::plot_dirs
};

// What validate_sweep found: the sweep file and each point's experiment request.
struct SweepPlan {
  SweepSpec spec;
  std::vector<ExperimentRequest> requests;  // one per point, in point order
};

// Reads the sweep file and validates every point's experiment (the experiment file with the
// point's overrides, every condition's agent, the protocol's parameters, the summary paths
// against the summary the protocol writes for no data) without running anything. Throws
// ConfigError with every problem of the sweep file and of every point, each reported once and
// marked with the points it concerns.
SweepPlan validate_sweep(const SweepRequest& request, Registry& registry);

struct SweepOutcome {
  std::string name;
  std::size_t points_total = 0;
  std::size_t points_done = 0;  // completed points (the rows of sweep.csv)
  bool interrupted = false;
  int stop_signal = 0;  // interrupted: the signal that stopped it, the job's with mpi (ExperimentOutcome's)
  std::vector<std::string> columns;  // of sweep.csv
  std::vector<Json> rows;
  // The rows of checks.csv: one per check of the completed points' summaries (their `checks`
  // object), in the order first met; empty when they have none.
  std::vector<Json> checks;
  std::vector<std::string> files;  // the sweep-level files written, relative to the output directory
  std::string plot_warning;        // as ExperimentOutcome::plot_warning
};

// Validates everything (ConfigError), writes DIR/sweep.yaml, runs the points one after another
// (each with run_experiment into DIR/point-NNN), rewrites DIR/sweep.csv (and DIR/checks.csv
// once a point's summary has checks) after each completed point and draws DIR/sweep.png at
// the end. Interrupted (request.stop): the running point ends as an interrupted experiment,
// no further point starts, and sweep.csv and checks.csv count the completed points only. A point's failure is rethrown with the point named, after sweep.csv was written
// for the points before it. Sweep-level files are written on rank 0 only (process_rank()).
SweepOutcome run_sweep(const SweepRequest& request, Registry& registry, std::ostream& out, std::ostream& err);

// run_sweep with the command line's exit codes: 0 done, 130 or 143 interrupted
// (interrupt_exit_code of outcome.stop_signal), 2 bad configuration
// (every error printed), 1 runtime failure.
int sweep_main(const SweepRequest& request, Registry& registry, std::ostream& out, std::ostream& err);

}  // namespace lida
