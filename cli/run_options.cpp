#include "run_options.hpp"
#include "plugin_path.hpp"

#include <unistd.h>

#include <csignal>
#include <iostream>

#include <lida/plugin.hpp>

#include "option_checks.hpp"

namespace lida::cli {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
extern "C" void on_run_signal(int signal) {
  g_signal = signal;
  g_stop = true;
}

}  // namespace

void add_rank_timeout_option(CLI::App& sub, RunOptions& o, CLI::Option* mpi_flag) {
  // At most a day: a rank silent for longer is lost by any measure, and the deadline arithmetic
  // stays far from overflow.
  sub.add_option("--rank-timeout", o.rank_timeout,
                 "with --mpi: seconds a rank waits for a word from another (rank 0 from each rank, the others "
                 "from rank 0, every rank in MPI_Init; each sends a heartbeat every second) before it takes it for "
                 "stopped, hung or lost and ends the job with exit 1, rank 0 keeping the completed trials (default " +
                     std::to_string(mpi::kDefaultRankTimeout.count()) + "; docs/cluster.md)")
      ->check(integer_in(1, 86400))
      ->needs(mpi_flag);
}

ProgressMode progress_mode(const std::string& choice, std::ostream& err) {
  if (choice == "bar") return ProgressMode::kBar;
  if (choice == "lines") return ProgressMode::kLines;
  if (choice == "none") return ProgressMode::kNone;
  // auto: a bar on a terminal, plain lines otherwise.
  return &err == &std::cerr && ::isatty(STDERR_FILENO) ? ProgressMode::kBar : ProgressMode::kLines;
}

Registry command_registry() {
  Registry registry;
  register_builtins(registry);
  load_path_plugins(registry);
  return registry;
}

int run_interruptible(const std::function<int(const std::atomic<bool>* stop, const std::atomic<int>* signal)>& body) {
  g_stop = false;
  g_signal = 0;
  auto previous_int = std::signal(SIGINT, on_run_signal);
  auto previous_term = std::signal(SIGTERM, on_run_signal);
  auto restore = [&] {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
  };
  int code = 1;
  try {
    code = body(&g_stop, &g_signal);
  } catch (...) {
    restore();
    throw;
  }
  restore();
  return code;
}

}  // namespace lida::cli
