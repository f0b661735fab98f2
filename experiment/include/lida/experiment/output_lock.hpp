#pragma once

// The output directory of a run (`--out DIR`): held by one run at a time, and holding the files
// of one run only (docs/experiments.md, "The output directory").

#include <string>

namespace lida {

// The lock file in an output directory while a run holds it; never listed as a result.
inline constexpr const char* kOutputLockName = ".lida.lock";

// Holds DIR for this process: DIR/.lida.lock (created with DIR if needed), locked with
// flock() and holding this process's id. Another run holding DIR is a ConfigError naming DIR
// and the holder's pid; a directory that cannot be made or locked a RuntimeError. The lock
// file is removed when the lock is let go, so a finished directory holds the results alone.
class OutputLock {
 public:
  explicit OutputLock(const std::string& dir);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// Whether `name` is a temporary file of a run (NAME.part, NAME.part.<pid>, .NAME.<pid>.part).
bool is_temporary_output(const std::string& name);

}  // namespace lida
