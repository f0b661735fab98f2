#pragma once

// Child processes (plot scripts): started without a shell, with this process's environment.

#include <string>
#include <vector>

namespace lida {

struct ProcessResult {
  bool started = false;  // false: it could not be started (`error` says why)
  int exit_code = -1;    // its exit code, or 128 + the signal that ended it
  std::string output;    // with capture: what it printed on stdout and stderr, together
  std::string error;
};

// Runs `argv` (argv[0] a path) and waits for it. With `capture`, its stdout and stderr are
// collected into `output`; without, they are this process's.
ProcessResult run_process(const std::vector<std::string>& argv, bool capture = false);

}  // namespace lida
