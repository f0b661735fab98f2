#pragma once

// The output directory of a run (`--out DIR`): held by one run at a time, and holding the files
// of one run only (docs/experiments.md, "The output directory").

#include <memory>
#include <string>
#include <vector>

namespace lida {

class Registry;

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

// The files a kind of run writes into its output directory, by exact name: what `--overwrite`
// may clear. Anything else in the directory is not lida's.
struct OutputKind {
  std::string marker;                  // a file every such directory holds once a run started
  std::vector<std::string> names;      // the other files it writes
  std::vector<std::string> dirs;       // the subdirectories it writes, removed whole
  std::string point_prefix;            // subdirectories of that prefix holding an experiment's files (a sweep's points)
  std::shared_ptr<const OutputKind> point_kind;  // the kind of those subdirectories
  bool resumable = false;              // whether the command has --resume
};

// An experiment's files: effective_config.yaml and faults.json (the runner's), the files every
// registered protocol says it writes (Protocol::output_files: its data, summary.json, report.md
// and its plot script's figures), the units kept for a resume (.units/) and the traces of chosen
// trials (traces/).
OutputKind experiment_output_kind(const Registry& registry);
// A sweep's files: sweep.yaml, sweep.csv, checks.csv, sweep.png and point-*/ (experiments).
OutputKind sweep_output_kind(const Registry& registry);

// Whether `name` is a temporary file of a run (NAME.part, NAME.part.<pid>, .NAME.<pid>.part).
// temporary_of: the NAME it is a temporary file of ("" when it is none).
std::string temporary_of(const std::string& name);
bool is_temporary_output(const std::string& name);

// Before a run writes into DIR (holding its OutputLock): an empty DIR (or none, or one with
// only the lock file) is fine; so is any DIR with `resume`. A DIR is a lida output directory of
// `kind` when it holds kind.marker; its files are then lida's when `kind` names them (and the
// unfinished temporary files of those names); every file of a DIR without the marker is not
// lida's. Otherwise, without `overwrite`, a ConfigError: DIR holds files of another run, or
// files that are not lida's, named as such. With `overwrite`, lida's files are removed first;
// a DIR without kind.marker, or holding anything that is not lida's (other files, other
// subdirectories), is a ConfigError naming them as not lida's, and nothing is removed.
void claim_output_dir(const std::string& dir, const OutputKind& kind, bool overwrite, bool resume);

}  // namespace lida
