#pragma once

// The output directory of a run (`--out DIR`): held by one run at a time, and holding the files
// of one run only (docs/experiments.md, "The output directory").

#include <string>
#include <vector>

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

// The files a kind of run writes into its output directory: what `--overwrite` may clear.
struct OutputKind {
  std::string marker;                  // a file every such directory holds once a run started
  std::vector<std::string> names;      // the files it writes by name
  std::vector<std::string> suffixes;   // and the files it writes by kind (".csv", ".png", …)
  std::vector<std::string> dirs;       // the subdirectories it writes, removed whole
  std::string point_prefix;            // subdirectories of that prefix holding an experiment's files (a sweep's points)
  bool resumable = false;              // whether the command has --resume
};

// An experiment's files: effective_config.yaml, the CSV, JSON, Markdown, PNG and YAML files its
// protocol, its plot script and the runner (faults.json) write, the units kept for a
// resume (.units/) and the traces of chosen trials (traces/).
OutputKind experiment_output_kind();
// A sweep's files: sweep.yaml, sweep.csv, checks.csv, sweep.png and point-*/ (experiments).
OutputKind sweep_output_kind();

// Whether `name` is a temporary file of a run (NAME.part, NAME.part.<pid>, .NAME.<pid>.part).
bool is_temporary_output(const std::string& name);

// Before a run writes into DIR (holding its OutputLock): an empty DIR (or none, or one with
// only the lock file) is fine; so is any DIR with `resume`. Otherwise, without `overwrite`, a
// ConfigError: DIR holds files of another run. With `overwrite`, the files of `kind` are
// removed first; a DIR without kind.marker, or holding anything the run did not write (other
// files, other subdirectories), is a ConfigError naming them, and nothing is removed.
void claim_output_dir(const std::string& dir, const OutputKind& kind, bool overwrite, bool resume);

}  // namespace lida
