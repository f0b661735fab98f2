#pragma once

// Sweep files (docs/sweeps.md): an experiment file and the values of a few of its keys; each
// combination is a point.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lida/error.hpp"
#include "lida/params.hpp"

namespace lida {

// One point of a sweep: the values of the swept keys, as `--set` overrides of the experiment.
struct SweepPoint {
  std::size_t index = 0;
  std::string dir;  // "point-000", relative to the sweep's output directory
  // key → value text (a scalar as written, a list or map in YAML flow style), in the order of
  // SweepSpec::keys; a key a `points:` entry does not set is absent.
  std::vector<std::pair<std::string, std::string>> values;
  // Where each value was written (file, line, column, key path in the sweep file), by its
  // override text "key=value", so that a problem of the value points at the sweep file.
  std::vector<std::pair<std::string, SourceMark>> marks;

  // The overrides of this point, "key=value" in key order.
  std::vector<std::string> overrides() const;
  // "key=value, key=value" for messages.
  std::string label() const;
};

// A validated sweep file.
//
//   name: believed-mass                    # optional, default: the file name without extension
//   experiment: ../experiments/wolpert1995.yaml   # required, relative to this file
//   seed: 4                                # optional: every point's experiment seed
//   set: [protocol.params.movements=400]   # optional: overrides of every point
//   grid:                                  # the cartesian product, first key outermost
//     agent.modules.sms.params.believed_mass: [0.5, 0.7, 1.0]
//   points:                                # or: explicit points (instead of grid)
//     - {agent.modules.sms.params.believed_mass: 0.5}
//   summary: [peak_bias_m, conditions[eta=1].variance_plateau_m2]   # optional
//   plot: {x: agent.modules.sms.params.believed_mass, y: peak_bias_m}  # optional, or false
struct SweepSpec {
  std::string file;
  std::string base_dir;
  std::string name;
  std::string experiment_file;  // as resolved against base_dir
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;                             // the file's `set`
  std::vector<std::pair<std::string, SourceMark>> set_marks;  // override text → position
  std::vector<std::string> keys;                             // the swept keys, in column order
  std::vector<SweepPoint> points;
  // Summary paths for sweep.csv; empty with summary_all: every scalar of summary.json.
  std::vector<std::string> summary;
  std::vector<SourceMark> summary_marks;
  bool summary_all = true;
  // sweep.png: plot_x a swept key, plot_y summary paths (one panel each). No `plot:` key:
  // x is the first swept key and y the `summary:` list (no plot without either).
  bool plot = true;
  bool plot_given = false;
  std::string plot_x;
  std::vector<std::string> plot_y;
  std::vector<SourceMark> plot_y_marks;
};

// Reads and checks a sweep file (not the experiment: see validate_sweep). Throws ConfigError
// with every problem found (file:line:col and key path).
SweepSpec load_sweep(const std::string& path);
SweepSpec parse_sweep(const std::string& text, const std::string& file);

// A sweep file as read, with its problems collected rather than thrown, so that validate_sweep
// reports them together with those of the points.
struct ParsedSweep {
  SweepSpec spec;
  Diagnostics diag;
  bool usable = false;  // the experiment file exists and the points could be listed
};
ParsedSweep read_sweep_file(const std::string& path);

// The key path of an override's text: "a.b=1" -> "a.b".
std::string path_of_override(const std::string& text);

}  // namespace lida
