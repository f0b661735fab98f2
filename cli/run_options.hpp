#pragma once

// What `lida experiment` and `lida sweep` share: the options both take, the request they fill,
// the registry they load and Ctrl-C or SIGTERM, which stop a run after the trials under way.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <lida/experiment/distributed.hpp>
#include <lida/experiment/progress.hpp>
#include <lida/logging.hpp>
#include <lida/registry.hpp>

#include <CLI/CLI.hpp>

namespace lida::cli {

// The options as typed (CLI11 fills them).
struct RunOptions {
  std::string file;
  std::string out;
  std::int64_t seed = -1;  // -1: not given
  std::vector<std::string> sets;
  unsigned threads = 1;
  bool mpi = false;
  std::int64_t rank_timeout = mpi::kDefaultRankTimeout.count();  // seconds
  bool no_plots = false;
  bool resume = false;
  bool overwrite = false;
  std::string progress = "auto";
  std::vector<std::string> logs;  // --log, as typed
};

// The value of --progress (auto, bar, lines, none; the option checks the spelling): auto is a
// bar when `err` is the terminal's standard error, plain lines otherwise.
ProgressMode progress_mode(const std::string& choice, std::ostream& err);

// Adds --rank-timeout (it needs `mpi_flag`, the command's --mpi) to `sub`.
void add_rank_timeout_option(CLI::App& sub, RunOptions& o, CLI::Option* mpi_flag);

// Copies the options into an ExperimentRequest or a SweepRequest (the same fields); `stop` is
// what Ctrl-C and SIGTERM set, `signal` which of them did (run_interruptible).
template <class Request>
void fill_request(Request& req, const RunOptions& o, const std::atomic<bool>* stop, const std::atomic<int>* signal,
                  std::ostream& err) {
  req.file = o.file;
  req.out_dir = o.out;
  if (o.seed >= 0) req.seed = static_cast<std::uint64_t>(o.seed);
  req.sets = o.sets;
  req.threads = o.threads;
  req.mpi = o.mpi;
  req.rank_timeout = std::chrono::seconds(o.rank_timeout);
  req.plots = !o.no_plots;
  req.resume = o.resume;
  req.overwrite = o.overwrite;
  req.progress = progress_mode(o.progress, err);
  req.stop = stop;
  req.stop_signal = signal;
  req.logs = parse_log_options(o.logs);
}

// The built-in types and the plugins of LIDA_PLUGIN_PATH.
Registry command_registry();

// Runs `body` with SIGINT (Ctrl-C) and SIGTERM (`timeout`, systemd, a batch system's time
// limit) setting the flag it is given instead of ending the process; the previous handlers are
// restored afterwards; `signal` is the signal that set the flag (0 before). Returns what `body`
// returns: the run's own exit code (interrupt_exit_code: 143 for SIGTERM, 130 for SIGINT), which
// in an MPI job is that of the signal that stopped the job, on every rank.
int run_interruptible(const std::function<int(const std::atomic<bool>* stop, const std::atomic<int>* signal)>& body);

}  // namespace lida::cli
