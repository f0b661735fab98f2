#include "run_options.hpp"
#include "plugin_path.hpp"

#include <unistd.h>

#include <csignal>
#include <iostream>

#include <lida/plugin.hpp>

namespace lida::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_run_sigint(int) { g_stop = true; }

}  // namespace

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

int run_interruptible(const std::function<int(const std::atomic<bool>* stop)>& body) {
  g_stop = false;
  auto previous = std::signal(SIGINT, on_run_sigint);
  int code = 1;
  try {
    code = body(&g_stop);
  } catch (...) {
    std::signal(SIGINT, previous);
    throw;
  }
  std::signal(SIGINT, previous);
  return code;
}

}  // namespace lida::cli
